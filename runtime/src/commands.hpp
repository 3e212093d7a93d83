#pragma once
// The subcommands of the gouge command.

namespace gouge::cli {

struct DemoOptions {
  int grains = 3000;
  int threads = 0;  // 0: all cores
  unsigned seed = 1;
  double stress = 10e6;  // Pa, target normal stress on the top plate
};

int run_demo(const DemoOptions& options);
int print_info();

}  // namespace gouge::cli
