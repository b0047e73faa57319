#!/usr/bin/env bash
# Builds and runs pinocchio_timing.cpp against the C++ Pinocchio of the `pin` wheel (headers and libraries under its
# cmeel prefix), -O3, on the PUMA 560 URDF of robots/ and the Panda of example-robot-data. Compare with
# `cargo bench -p generated` on the same machine.
# Usage: tests/independent/pinocchio_timing.sh   (needs: pip install pin example-robot-data cmeel-eigen cmeel-urdfdom-headers)
set -euo pipefail
cd "$(dirname "$0")/../.."
prefix=$(python3 -c "import cmeel, os; print(os.path.join(os.path.dirname(os.path.dirname(cmeel.__file__)), 'cmeel.prefix'))")
[ -d "$prefix/include/eigen3" ] || { echo "Eigen headers missing: pip install cmeel-eigen cmeel-urdfdom-headers" >&2; exit 1; }
# The binary is kept under target/ and rebuilt only when the source is newer (the build takes minutes).
out=target/pinocchio-timing
mkdir -p "$out"
[ "$out/timing" -nt tests/independent/pinocchio_timing.cpp ] || g++ -std=c++17 -O3 -DNDEBUG -DPINOCCHIO_WITH_URDFDOM -DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3 \
    -DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0 -DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0 -DBOOST_MPL_LIMIT_LIST_SIZE=30 \
    -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 tests/independent/pinocchio_timing.cpp -o "$out/timing" \
    -I"$prefix/include" -I"$prefix/include/eigen3" -I"$prefix/include/urdfdom_headers" -I"$prefix/include/urdfdom" -L"$prefix/lib" -Wl,-rpath,"$prefix/lib" \
    -lpinocchio_default -lpinocchio_parsers -lurdfdom_model -lconsole_bridge
"$out/timing" robots/descriptions/puma560.urdf "$prefix/share/example-robot-data/robots/panda_description/urdf/panda.urdf"
