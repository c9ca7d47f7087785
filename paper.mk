# paper.mk - the paper's parameter study, included at the end of the Makefile.
#
#   make paper        install what is missing, build, run scenes/paper_study.scene: the
#                     default grid (under an hour on two cores; a sweep that is interrupted
#                     continues where it stopped): frames/paper_study/strength.csv, tests.csv
#                     and the charts (docs/paper_study.md)
#   make paper-quick  the --quick grid (under 5 minutes) into frames/paper_study_quick/
#   make paper-table1 a parameter set for each of Table 1's four depth rows,
#                     scenes/paper_table1.scene (6000 disks, 16 tests, about 50 minutes on two
#                     cores) into frames/paper_table1/: strength.csv and the map of the four
#                     sets against the rows

.PHONY: paper paper-quick paper-table1

# The cache of a sweep is keyed by every parameter of a test and by the code that runs it:
# SWEEP_CODE_ID hashes the sources of the physics and of the biaxial protocol (not
# bx_strength.c: peaks and envelopes are recomputed from the stored rows), so a change there
# recomputes the tests instead of reading back results of the old code (unless --any-code).
SWEEP_CODE_SRC := $(sort $(wildcard src/core/bx_test.c src/core/bx_test.h src/core/dem_*.c src/core/dem_*.h src/core/law_*.h))
SWEEP_CODE_ID  := $(shell cat $(SWEEP_CODE_SRC) 2>/dev/null | cksum | tr ' ' '-')
$(BUILD)/obj/sweep/sweep_cache.o: CFLAGS += -DSWEEP_CODE_ID='"$(SWEEP_CODE_ID)"'
$(BUILD)/obj/sweep/sweep_cache.o: $(SWEEP_CODE_SRC)

paper: deps
	@$(MAKE) --no-print-directory regolith
	./regolith sweep scenes/paper_study.scene

paper-quick: deps
	@$(MAKE) --no-print-directory regolith
	./regolith sweep scenes/paper_study.scene --quick

paper-table1: deps
	@$(MAKE) --no-print-directory regolith
	./regolith sweep scenes/paper_table1.scene
