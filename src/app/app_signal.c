/* app_signal.c - Ctrl-C and SIGTERM for the long commands (chart, sweep): the handler only
 * sets app_interrupted, the one flag a handler may share with the program; the runs poll it,
 * finish or remove what is in flight and keep every earlier result. */
#include <signal.h>
#include <string.h>

#include "app.h"

static void on_signal(int sig) {
    (void)sig;
    app_interrupted = 1;
}

void app_catch_interrupts(void) {
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}
