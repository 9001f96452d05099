// shadelab: a shading lab for area, ambient and environment lighting. See README.md.
#include "cli/cli.h"

int main(int argc, char** argv) { return shadelab::cli::run(argc, argv); }
