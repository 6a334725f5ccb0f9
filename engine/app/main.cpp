// vsnet command line (placeholder entry until the runner lands; see engine/app).
#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--version") == 0) {
    std::printf("vsnet %s\n", VSNET_VERSION);
    return 0;
  }
  std::fprintf(stderr, "usage: vsnet --version\n");
  return 2;
}
