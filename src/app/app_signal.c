/* app_signal.c - Ctrl-C and SIGTERM for every command: the handler only records the signal's
 * number in app_interrupted, the one flag a handler may share with the program; the runs poll
 * it, finish or remove what is in flight, keep every earlier result, and exit with 128 + that
 * number (130 for SIGINT, 143 for SIGTERM), as shells and schedulers expect. */
#include <signal.h>
#include <string.h>

#include "app.h"

static void on_signal(int sig) { app_interrupted = sig; }

void app_catch_signals(void) {
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}
