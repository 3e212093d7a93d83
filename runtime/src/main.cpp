// gouge: the command-line front end.
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"gouge: DEM of sheared granular fault gouge with grain fragmentation"};
  app.require_subcommand(1);

  gouge::cli::DemoOptions demo;
  CLI::App* demo_command = app.add_subcommand(
      "demo", "Kernel demo: compress a few thousand spheres between corrugated plates to 10 MPa");
  demo_command->add_option("--grains", demo.grains, "Number of grains")
      ->check(CLI::Range(10, 200000));
  demo_command->add_option("--threads", demo.threads, "Threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  demo_command->add_option("--seed", demo.seed, "Random seed of the packing");
  demo_command->add_option("--stress", demo.stress, "Target normal stress, Pa")
      ->check(CLI::PositiveNumber);

  CLI::App* info_command =
      app.add_subcommand("info", "Print the SIMD kernel chosen, threads and build facts");

  CLI11_PARSE(app, argc, argv);
  try {
    if (demo_command->parsed()) return gouge::cli::run_demo(demo);
    if (info_command->parsed()) return gouge::cli::print_info();
  } catch (const std::exception& error) {
    std::cerr << "gouge: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
