#pragma once
// Replacing a file so that, whatever happens (an exception, a kill, a power
// cut), the path holds either the complete old file or the complete new one:
// write to PATH.tmp beside it, fsync, rename onto PATH, fsync the directory.
// Checkpoints and the XDMF sidecar are written this way.

#include <filesystem>
#include <functional>
#include <string_view>

namespace gouge::output {

// PATH with ".tmp" appended: the name the new file is written under. It is in
// the same directory, because rename is atomic only within one file system.
std::filesystem::path temporary_path(const std::filesystem::path& path);

// Calls write(temporary) to create the new file under temporary_path(path)
// (any stale one from an earlier crash is removed first), makes it durable and
// renames it onto `path`. The callback must have closed the file when it
// returns. If it throws, the temporary is removed, `path` is untouched and the
// exception propagates as it was. Failures of fsync or rename throw
// OutputError.
void atomic_replace(const std::filesystem::path& path,
                    const std::function<void(const std::filesystem::path& temporary)>& write);

// atomic_replace for a file whose whole contents are at hand.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace gouge::output
