# validate.mk - each gallery law over its range at several seeds (docs/validate.md), included at
# the end of the Makefile.
#
#   make validate        install what is missing, build, run every study of `regolith validate`
#                        into frames/validate/ (resumable: a run already done is read back)
#   make validate-laws   the gallery laws' studies only; make validate-field the field comparison
#   make validate-quick  the --quick plan (one seed, two points per sweep, small beds) into
#                        frames/validate_quick/ (tests/test_validate.c runs it in make test)

.PHONY: validate validate-quick validate-laws validate-field

# The two halves, for a budget or a cluster of one's own: the gallery's laws over their range
# and seeds, and the field comparison (the beds' strength, the trench's and the footing's
# thresholds beside their predictions). `make validate` is both.
VALIDATE_LAWS  := hopper,hopper_clog,column,crater,bootprint,trench_repose,shear,biaxial,footing_seeds
VALIDATE_FIELD := trench_threshold,footing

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

validate-laws: deps
	@$(MAKE) --no-print-directory regolith
	./regolith validate --only $(VALIDATE_LAWS)

validate-field: deps
	@$(MAKE) --no-print-directory regolith
	./regolith validate --only $(VALIDATE_FIELD)

validate-quick: deps
	@$(MAKE) --no-print-directory regolith
	./regolith validate --quick
