// Pinocchio's C++ algorithms timed on the robots whose generated models `cargo bench -p generated` times: the
// PUMA 560 (robots/descriptions/puma560.urdf, the same file as the generated `Puma560Urdf`) and the Panda arm of
// example-robot-data (7 joints, fingers locked; the generated `Panda` has the same joint structure). One process,
// random states drawn once, each algorithm timed over batches; the median batch per call is printed.
//
// Build and run: tests/independent/pinocchio_timing.sh (needs: pip install pin example-robot-data cmeel-eigen cmeel-urdfdom-headers).

#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/algorithm/regressor.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

using namespace pinocchio;

static double median_ns(const std::function<void(size_t)>& call, size_t states) {
    const size_t batch = 2000, batches = 31;
    std::vector<double> per_call;
    for (size_t warm = 0; warm < batch; ++warm) call(warm % states);
    for (size_t b = 0; b < batches; ++b) {
        auto start = std::chrono::steady_clock::now();
        for (size_t k = 0; k < batch; ++k) call(k % states);
        auto stop = std::chrono::steady_clock::now();
        per_call.push_back(std::chrono::duration<double, std::nano>(stop - start).count() / batch);
    }
    std::sort(per_call.begin(), per_call.end());
    return per_call[batches / 2];
}

static void run(const std::string& label, const std::string& path, const std::vector<std::string>& lock,
                const std::string& tip) {
    Model full;
    pinocchio::urdf::buildModel(path, full);
    std::vector<JointIndex> locked;
    for (auto& name : lock) locked.push_back(full.getJointId(name));
    Model model = locked.empty() ? full : buildReducedModel(full, locked, neutral(full));
    Data data(model);
    const FrameIndex frame = tip.empty() ? FrameIndex(model.nframes - 1) : model.getFrameId(tip);
    const size_t states = 64;
    std::vector<Eigen::VectorXd> q, v, a, tau;
    std::srand(2026);
    for (size_t k = 0; k < states; ++k) {
        q.push_back(randomConfiguration(model, -Eigen::VectorXd::Ones(model.nq), Eigen::VectorXd::Ones(model.nq)));
        v.push_back(Eigen::VectorXd::Random(model.nv));
        a.push_back(Eigen::VectorXd::Random(model.nv));
        tau.push_back(rnea(model, data, q[k], v[k], a[k]));
    }
    Data::Matrix6x J(6, model.nv);
    std::printf("%s (%d joints, tip frame `%s`)\n", label.c_str(), int(model.nv), model.frames[frame].name.c_str());
    auto row = [&](const char* what, const std::function<void(size_t)>& call) {
        std::printf("  %-36s %9.1f ns\n", what, median_ns(call, states));
    };
    row("rnea", [&](size_t k) { rnea(model, data, q[k], v[k], a[k]); });
    row("crba", [&](size_t k) { crba(model, data, q[k], Convention::WORLD); });
    row("computeCoriolisMatrix", [&](size_t k) { computeCoriolisMatrix(model, data, q[k], v[k]); });
    row("computeGeneralizedGravity", [&](size_t k) { computeGeneralizedGravity(model, data, q[k]); });
    row("computeJointTorqueRegressor", [&](size_t k) { computeJointTorqueRegressor(model, data, q[k], v[k], a[k]); });
    row("aba", [&](size_t k) { aba(model, data, q[k], v[k], tau[k], Convention::WORLD); });
    row("framesForwardKinematics (all frames)", [&](size_t k) { framesForwardKinematics(model, data, q[k]); });
    row("forwardKinematics + tip placement", [&](size_t k) {
        forwardKinematics(model, data, q[k]);
        updateFramePlacement(model, data, frame);
    });
    row("computeFrameJacobian (tip, LWA)", [&](size_t k) {
        J.setZero();
        computeFrameJacobian(model, data, q[k], frame, LOCAL_WORLD_ALIGNED, J);
    });
    row("tip classical acceleration at qdd=0", [&](size_t k) {
        forwardKinematics(model, data, q[k], v[k], Eigen::VectorXd::Zero(model.nv));
        getFrameClassicalAcceleration(model, data, frame, LOCAL_WORLD_ALIGNED);
    });
    row("computeRNEADerivatives", [&](size_t k) { computeRNEADerivatives(model, data, q[k], v[k], a[k]); });
    row("computeABADerivatives", [&](size_t k) { computeABADerivatives(model, data, q[k], v[k], tau[k]); });
}

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: %s PUMA560.urdf PANDA.urdf\n", argv[0]);
        return 2;
    }
    run("PUMA 560", argv[1], {}, "");
    run("Panda", argv[2], {"panda_finger_joint1", "panda_finger_joint2"}, "panda_link8");
    return 0;
}
