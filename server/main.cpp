// psplab entry point: hands the command line to run_cli (server/cli/dispatch.cpp).
#include <iostream>
#include <string>
#include <vector>

#include "server/cli/dispatch.hpp"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return psplab::run_cli(args, std::cout, std::cerr);
}
