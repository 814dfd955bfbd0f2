// psplab command-line entry point; the commands live in server/cli.cpp.
#include <cstdio>

int main() {
  std::puts("psplab: commands are being added (fk, ik, dynamics, run)");
  return 0;
}
