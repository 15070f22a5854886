# Convenience targets; ./setup.sh installs what they need.
BUILD ?= build
JOBS ?= $(shell nproc)
OUT ?= gridtrace.png

.PHONY: all build configure run test golden clean
all: build

configure:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: configure
	cmake --build $(BUILD) -j$(JOBS)

# The window on the default scene (Cornell box) where there is a display; headless, a render of
# it to $(OUT) with the GPU frame time. Builds only the gridtrace binary.
run: configure
	cmake --build $(BUILD) --target gridtrace -j$(JOBS)
	@if [ -n "$$DISPLAY$$WAYLAND_DISPLAY" ]; then ./$(BUILD)/gridtrace view; \
	else echo "no display: rendering headless to $(OUT)"; ./$(BUILD)/gridtrace render --out $(OUT); fi

# The whole suite on lavapipe with validation layers on (any validation error fails a test).
test: build
	cd $(BUILD) && GT_VALIDATION=1 ctest --output-on-failure -j2 --timeout 1500

# Re-render the golden images (an explicit step: never done by the tests themselves).
golden: build
	GT_BLESS=1 ./$(BUILD)/tests/render_tests --gtest_filter='*Golden*uniform*:*EffectGolden*'

clean:
	rm -rf $(BUILD)
