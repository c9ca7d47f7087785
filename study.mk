# study.mk - the speed-accuracy study, included at the end of the Makefile.
#
#   make chart        install what is missing, build, run the study (about 15 minutes on two
#                     cores): frames/study/speed_accuracy.csv and .png, stability_map.csv and
#                     .png, components.csv and .png (docs/speed_accuracy.md reads them)
#   make chart-quick  the small variant (under 2 minutes; tests/test_study_chart.c runs it)
#   make bench-components
#                     what each physics component costs per step on the 4,000-disk packing
#                     (tools/bench_components.sh: medians of 3; `make bench` may call it)

.PHONY: chart chart-quick bench-components

chart: deps
	@$(MAKE) --no-print-directory regolith
	./regolith chart

chart-quick: deps
	@$(MAKE) --no-print-directory regolith
	./regolith chart --quick -o build/study_quick

BENCH_COMPONENTS := $(BUILD)/bench/bench_components

bench-components: $(BENCH_COMPONENTS)
	@tools/bench_components.sh
