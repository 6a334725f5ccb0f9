#pragma once
// `vsnet compare` and `vsnet merge`: batches of runs, each case in its own
// child process (a crash or hang loses only that case).

namespace vsnet {

int compare_command(int argc, char** argv);
int merge_command(int argc, char** argv);

}  // namespace vsnet
