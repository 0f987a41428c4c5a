// Build tool: writes VisualStyleJavaScript() (studio/visual_style.h) to the file named by its
// one argument, for the snapshot viewer's embedding (studio/snapshot.cmake).
#include <cstdio>
#include <fstream>

#include "studio/visual_style.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: gos_visual_style_js OUT.js\n");
    return 2;
  }
  std::ofstream out(argv[1], std::ios::binary | std::ios::trunc);
  out << gos::VisualStyleJavaScript();
  out.close();
  if (!out) {
    std::fprintf(stderr, "gos_visual_style_js: cannot write %s\n", argv[1]);
    return 1;
  }
  return 0;
}
