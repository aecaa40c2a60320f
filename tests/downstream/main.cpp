// Loads the installed LWR 4+ model and prints the mass and friction measures at one posture.
#include <cstdio>
#include <memory>

#include <natmotion/natmotion.hpp>

int main() {
    const auto model = natmotion::load_urdf_file(natmotion::installed_model_path("kuka_lwr4plus.urdf"));
    natmotion::Data data(model);
    Eigen::VectorXd q(7);
    q << 0.3, -0.6, 0.2, 1.2, -0.4, 0.8, 0.1;
    auto friction = std::make_shared<natmotion::AtanFriction>(model->dof());
    const natmotion::Measure mass(*model, {natmotion::MeasureTerm::mass()});
    const natmotion::Measure friction_force(*model, {natmotion::MeasureTerm::friction_force()}, friction);
    Eigen::VectorXd gradient(model->dof());
    const double c_mass = mass.value_and_gradient(*model, data, q, gradient);
    const double c_friction = friction_force.value(*model, data, q);
    std::printf("natmotion downstream: %s, %d joints, moving mass %.3f kg\n", model->robot_name.c_str(), model->dof(),
                model->moving_mass);
    std::printf("c_mass = %.6g kg^-3 (|grad| %.3g), c_friction_force = %.6g N^2\n", c_mass, gradient.norm(),
                c_friction);
    return (c_mass < 0.0 && c_friction > 0.0) ? 0 : 1;
}
