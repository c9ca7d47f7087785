# render.mk - the renderer's own targets, included at the end of the Makefile.
#
#   make snapshots              regenerate tests/golden/*.png after an intended change to the
#                               pictures (the renderer's and each gallery scene's tiny
#                               [snapshot] variant), and print per image what changed (max
#                               channel difference, share of pixels that differ); review with
#                               git diff
#   make movie FRAMES=DIR       DIR/frame_%05d.png -> DIR.mp4 (H.264, crf 20, veryfast);
#                               installs ffmpeg from Debian first if it is missing
#                               (FPS=30 frames per second, MOVIE=path.mp4 to choose the output)
#   make gallery                every scene of scenes/gallery/ (not _*.scene) into
#                               frames/gallery/<scene>/ (frames, CSVs, movie.mp4, poster.png)
#                               and frames/gallery/index.html (tools/gallery.sh; JOBS=N)
#   make bench-render           ms per frame (draw, read-back, encode) at 1280x720 for
#                               4,000 and 40,000 disks (BENCH_DISKS="4000 40000")
#   make test-render            the renderer's tests only
#   make valgrind-render        the same under valgrind (Mesa's own leaks suppressed)

RENDER_BENCH := $(BUILD)/bench/bench_render
GOLDEN_TESTS := $(BUILD)/tests/test_render_snapshot $(BUILD)/tests/test_render_gallery

.PHONY: bench-render test-render valgrind-render gallery

gallery: deps
	@$(MAKE) --no-print-directory regolith
	@tools/gallery.sh

$(RENDER_BENCH): bench/bench_render.c $(LIBRENDER) $(LIBCORE) | $(BUILD)/bench
	$(CC) $(CFLAGS) $(INC_render) $(CORE_CFLAGS) $(RENDER_CFLAGS) $< -o $@ $(LDFLAGS) \
	  $(LIBRENDER) $(LIBCORE) $(RENDER_LIBS) $(CORE_LIBS)

BENCH_DISKS ?= 4000 40000
bench-render: $(RENDER_BENCH)
	@$(RENDER_BENCH) $(BENCH_DISKS)

test-render: $(TEST_RENDER_BIN)
	@tools/run_tests.sh $(TEST_RENDER_BIN)

# The snapshot tests compare with the golden images; with REGOLITH_UPDATE_GOLDEN=1 they
# rewrite those that changed and report the difference instead of failing. The gallery's
# (test_render_gallery: each gallery scene's [snapshot] variant) runs ./regolith.
snapshots: $(GOLDEN_TESTS)
	@$(MAKE) --no-print-directory regolith
	@mkdir -p tests/golden
	@for t in $(GOLDEN_TESTS); do REGOLITH_UPDATE_GOLDEN=1 $$t || exit 1; done

FPS ?= 30
movie:
	@test -n "$(FRAMES)" || { echo "usage: make movie FRAMES=frames/earth_vs_moon" >&2; exit 2; }
	@test -d "$(FRAMES)" || { echo "movie: no folder '$(FRAMES)' (run the scene first)" >&2; exit 1; }
	@tools/deps.sh movie
	@first=$$(ls "$(FRAMES)" | sed -n 's/^frame_\([0-9]\{5\}\)\.png$$/\1/p' | sort | head -n 1); \
	test -n "$$first" || { echo "movie: no frame_NNNNN.png in '$(FRAMES)'" >&2; exit 1; }; \
	out="$(if $(MOVIE),$(MOVIE),$(patsubst %/,%,$(FRAMES)).mp4)"; \
	ffmpeg -y -loglevel error -framerate $(FPS) -start_number $$(expr $$first + 0) \
	  -i "$(FRAMES)/frame_%05d.png" -c:v libx264 -preset veryfast -crf 20 -pix_fmt yuv420p \
	  -vf "pad=ceil(iw/2)*2:ceil(ih/2)*2" -movflags +faststart "$$out" && \
	echo "movie: wrote $$out ($$(ls "$(FRAMES)" | grep -c '^frame_[0-9]*\.png$$') frames at $(FPS) fps)"

# The renderer's tests under valgrind. Mesa leaks a little per context from
# OSMesaCreateContextAttribs and the framebuffers OSMesaMakeCurrent hangs off it;
# those are suppressed, anything else fails.
VALGRIND_SUPP := $(BUILD)/osmesa.supp
valgrind-render: $(TEST_RENDER_BIN)
	@printf '%s\n' '{' ' osmesa_leak_create' ' Memcheck:Leak' ' match-leak-kinds: definite,indirect' \
	  ' fun:*alloc' ' ...' ' fun:OSMesaCreateContext*' '}' '{' ' osmesa_leak_makecurrent' \
	  ' Memcheck:Leak' ' match-leak-kinds: indirect' ' fun:*alloc' ' ...' ' fun:OSMesaMakeCurrent' '}' \
	  > $(VALGRIND_SUPP)
	@for t in $(TEST_RENDER_BIN); do \
	  echo "valgrind $$t"; \
	  LP_NUM_THREADS=1 valgrind -q --leak-check=full --errors-for-leak-kinds=definite,indirect \
	    --error-exitcode=9 --suppressions=$(VALGRIND_SUPP) $$t > $(BUILD)/valgrind.log 2>&1 \
	    || { cat $(BUILD)/valgrind.log; exit 1; }; \
	done; echo "valgrind-render: no errors, no leaks"
