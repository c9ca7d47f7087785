/* docs_scenes.c - print the scene reference (docs/scenes.md) from the parser's key table:
 * `make docs` writes it, and tests/test_scene.c checks the committed file against it. */
#include <stdio.h>

#include "scene.h"

int main(void) {
    scene_print_reference(stdout);
    return fflush(stdout) ? 1 : 0;
}
