# The two commands a new user needs (Debian 12, as root or with sudo):
#   make run   installs what is missing, builds (Release) and runs the main job
#   make test  the same set-up, then every test
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
LAUNCH ?= params/sim.yaml

.PHONY: run test build deps bench clean

deps:
	bash scripts/install-deps.sh

build: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD_DIR) -j $(JOBS)

run: build
	$(BUILD_DIR)/bin/mavi_bringup $(LAUNCH)

# A test that hits its timeout runs once more (a failure is a failure at once). Why: one run in
# about ten of the whole suite has seen DdsTransport.TransientLocalReachesALateRemoteReader hang
# in Fast DDS's teardown under load (not reproduced alone); see the closing note of that stop.
test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --repeat after-timeout:2

bench: build
	$(BUILD_DIR)/bin/mavi_bench_transport

clean:
	rm -rf $(BUILD_DIR)
