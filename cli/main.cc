#include <iostream>

#include "cli/distribute.h"

int main(int argc, char** argv) { return echoloc::run_job(argc, argv, std::cout, std::cerr); }
