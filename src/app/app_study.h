/* app_study.h - `regolith chart`: the speed-accuracy study. */
#ifndef APP_STUDY_H
#define APP_STUDY_H

/* argv[0] is "chart". Returns the process's exit status. */
int app_study_main(int argc, char **argv);

#endif
