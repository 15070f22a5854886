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

# Headless render of the embedded default scene (Cornell box): writes $(OUT), prints the frame
# time. Builds the program only, not the test suite.
run: configure
	cmake --build $(BUILD) -j$(JOBS) --target gridtrace
	./$(BUILD)/gridtrace render --out $(OUT)

# The whole suite on lavapipe with validation layers on (any validation error fails a test).
test: build
	cd $(BUILD) && GT_VALIDATION=1 ctest --output-on-failure -j2 --timeout 1500

# Re-render the golden images (an explicit step: never done by the tests themselves).
golden: build
	GT_BLESS=1 ./$(BUILD)/tests/render_tests --gtest_filter='*Golden*uniform*'

clean:
	rm -rf $(BUILD)
