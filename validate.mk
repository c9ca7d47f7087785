# validate.mk - each gallery law over its range at several seeds (docs/validate.md), included at
# the end of the Makefile.
#
#   make validate        install what is missing, build, run every study of `regolith validate`
#                        into frames/validate/ (resumable: a run already done is read back)
#   make validate-quick  the --quick plan (one seed, two points per sweep, small beds) into
#                        frames/validate_quick/ (tests/test_validate.c runs it in make test)

.PHONY: validate validate-quick

# A run is read back instead of run again only when the core's code is the same: every source
# of src/core, since a study's runs measure with more than the contact laws and the integrator
# the sweep cache hashes (SWEEP_CODE_ID, paper.mk): the beds' deposition and compaction, the
# probes, the shear box and the strength fit. A change anywhere there runs every study again.
VALIDATE_CODE_SRC := $(sort $(wildcard src/core/*.c src/core/*.h))
VALIDATE_CODE_ID  := $(shell cat $(VALIDATE_CODE_SRC) 2>/dev/null | cksum | tr ' ' '-')
$(BUILD)/obj/app/validate_exec.o: CFLAGS += -DVALIDATE_CODE_ID='"$(VALIDATE_CODE_ID)"'
$(BUILD)/obj/app/validate_exec.o: $(VALIDATE_CODE_SRC)

validate: deps
	@$(MAKE) --no-print-directory regolith
	./regolith validate

validate-quick: deps
	@$(MAKE) --no-print-directory regolith
	./regolith validate --quick
