#include "natmotion/model/model.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>
#include <kdl/rigidbodyinertia.hpp>

#include "validation.hpp"

namespace natmotion {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

//! urdfdom reports parse errors only through console_bridge: collect them for the exception text.
class ErrorCollector : public console_bridge::OutputHandler {
public:
    void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
        if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
            if (!messages.empty()) messages += "; ";
            messages += text;
        }
    }
    std::string messages;
};

urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml) {
    static std::mutex console_mutex;  // console_bridge's handler is process-global
    std::lock_guard<std::mutex> lock(console_mutex);
    ErrorCollector collector;
    console_bridge::useOutputHandler(&collector);
    urdf::ModelInterfaceSharedPtr model;
    try {
        model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
        collector.messages += e.what();
    }
    console_bridge::restorePreviousOutputHandler();
    // urdfdom drops an element it cannot parse (an inertial with a "nan" mass, ...) and still returns
    // a model: any error it logged fails the load, or a link would silently lose its mass.
    if (!model || !collector.messages.empty()) {
        throw ModelError("malformed URDF: " +
                         (collector.messages.empty() ? std::string("urdfdom could not parse it") : collector.messages));
    }
    return model;
}

//! TinyXML parses recursively: a deeply nested file overflows the stack. Reject it before parsing.
//! Counts element nesting, skipping comments, CDATA, declarations, processing instructions and
//! quoted attribute values (which may contain '<' or '>').
void check_xml_depth(const std::string& xml) {
    int depth = 0;
    const std::size_t size = xml.size();
    for (std::size_t i = 0; i < size; ++i) {
        if (xml[i] != '<') continue;
        auto skip_to = [&](const char* end) {
            const std::size_t at = xml.find(end, i);
            i = at == std::string::npos ? size : at + std::strlen(end) - 1;
        };
        if (xml.compare(i, 4, "<!--") == 0) {
            skip_to("-->");
        } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
            skip_to("]]>");
        } else if (xml.compare(i, 2, "<?") == 0) {
            skip_to("?>");
        } else if (xml.compare(i, 2, "<!") == 0 || xml.compare(i, 2, "</") == 0) {
            if (xml[i + 1] == '/') --depth;
            skip_to(">");
        } else {
            char quote = 0;
            std::size_t j = i + 1;
            for (; j < size; ++j) {
                if (quote) {
                    if (xml[j] == quote) quote = 0;
                } else if (xml[j] == '"' || xml[j] == '\'') {
                    quote = xml[j];
                } else if (xml[j] == '>') {
                    break;
                }
            }
            const bool self_closing = j < size && xml[j - 1] == '/';
            if (!self_closing && ++depth > kMaxXmlDepth) {
                throw ModelError("malformed URDF: elements nested deeper than " + std::to_string(kMaxXmlDepth) +
                                 " levels");
            }
            i = j;
        }
    }
}

std::string number(double v) {
    std::ostringstream s;
    s.precision(10);
    s << v;
    return s.str();
}

//! The link graph must be a tree: no joint from a link to itself, no link with two parent joints, no cycle.
void check_tree(const urdf::ModelInterface& urdf) {
    for (const auto& [name, joint] : urdf.joints_) {
        if (joint->parent_link_name == joint->child_link_name) {
            throw ModelError("joint '" + name + "' connects link '" + joint->child_link_name +
                             "' to itself: a URDF must be a tree");
        }
        const urdf::LinkConstSharedPtr child = urdf.getLink(joint->child_link_name);
        if (child && child->parent_joint && child->parent_joint->name != name) {
            throw ModelError("link '" + child->name + "' is the child of two joints ('" + child->parent_joint->name +
                             "' and '" + name + "'): a URDF must be a tree (closed loops are not supported)");
        }
    }
    std::map<std::string, bool> seen;
    std::vector<urdf::LinkConstSharedPtr> stack{urdf.getRoot()};
    while (!stack.empty()) {
        const urdf::LinkConstSharedPtr link = stack.back();
        stack.pop_back();
        if (seen[link->name]) throw ModelError("link '" + link->name + "' closes a loop: a URDF must be a tree");
        seen[link->name] = true;
        for (const auto& c : link->child_links) stack.push_back(c);
    }
}

//! An element's attribute, "" when it has none.
std::string attribute(const TiXmlElement& element, const char* name) {
    const char* value = element.Attribute(name);
    return value ? value : "";
}

//! Setup-time checks of every link and joint of the file, each naming the element, the field and the
//! value: finite, within the magnitude bounds of model.hpp, non-negative where a negative value has no
//! physical meaning. (The strict physical checks of an inertia are check_moving_body's, on what moves.)
class PhysicsCheck {
public:
    void link(const urdf::Link& link) const {
        if (!link.inertial) return;
        const urdf::Inertial& in = *link.inertial;
        const std::string where = "link '" + link.name + "': inertial ";
        pose(in.origin, where + "origin");
        bounded(in.mass, 0.0, kMaxMass, where + "mass", "kg");
        const double entries[] = {in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz};
        const char* names[] = {"ixx", "iyy", "izz", "ixy", "ixz", "iyz"};
        for (int k = 0; k < 6; ++k) bounded(entries[k], -kMaxInertia, kMaxInertia, where + names[k], "kg m^2");
    }

    void joint(const urdf::Joint& j, const urdf::ModelInterface& urdf) const {
        const std::string where = "joint '" + j.name + "': ";
        pose(j.parent_to_joint_origin_transform, where + "origin");
        // a direction: any scale, but not one whose square overflows (KDL normalises it: NaN kinematics)
        const double axis[] = {j.axis.x, j.axis.y, j.axis.z};
        for (double a : axis) bounded(a, -kMaxLength, kMaxLength, where + "axis xyz", "");
        if (j.limits) {
            bounded(j.limits->lower, -kMaxJointPosition, kMaxJointPosition, where + "limit lower", "rad or m");
            bounded(j.limits->upper, -kMaxJointPosition, kMaxJointPosition, where + "limit upper", "rad or m");
            bounded(j.limits->velocity, 0.0, kInf, where + "limit velocity", "rad/s or m/s");
            bounded(j.limits->effort, 0.0, kInf, where + "limit effort", "Nm or N");
            const bool limited = j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::PRISMATIC;
            if (limited && j.limits->lower > j.limits->upper) {
                throw ModelError(where + "limit lower " + number(j.limits->lower) + " is above limit upper " +
                                 number(j.limits->upper));
            }
        }
        if (j.dynamics) {
            bounded(j.dynamics->damping, 0.0, kMaxJointDynamics, where + "dynamics damping", "Nm s/rad or N s/m");
            bounded(j.dynamics->friction, 0.0, kMaxJointDynamics, where + "dynamics friction", "Nm or N");
        }
        if (j.mimic) {
            if (!urdf.getJoint(j.mimic->joint_name) || j.mimic->joint_name == j.name) {
                throw ModelError(where + "mimic joint '" + j.mimic->joint_name + "' is not another joint of the URDF");
            }
            bounded(j.mimic->multiplier, -kMaxMimicFactor, kMaxMimicFactor, where + "mimic multiplier", "");
            bounded(j.mimic->offset, -kMaxJointPosition, kMaxJointPosition, where + "mimic offset", "rad or m");
        }
    }

private:
    static void finite(double v, const std::string& field) {
        if (!std::isfinite(v)) throw ModelError(field + " is not finite (" + number(v) + ")");
    }
    static void bounded(double v, double low, double high, const std::string& field, const std::string& unit) {
        finite(v, field);
        const std::string u = unit.empty() ? "" : " " + unit;
        if (v < low) throw ModelError(field + " " + number(v) + " is below " + number(low) + u);
        if (v > high) throw ModelError(field + " " + number(v) + " is above the bound " + number(high) + u);
    }
    static void pose(const urdf::Pose& p, const std::string& field) {
        const double position[] = {p.position.x, p.position.y, p.position.z};
        for (double v : position) bounded(v, -kMaxLength, kMaxLength, field + " xyz", "m");
        const double rotation[] = {p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w};
        for (double v : rotation) finite(v, field + " rpy");
    }
};

//! The strict physical checks, where the dynamics use an inertia: a body that moves (carried by a chain
//! joint), its links lumped. Its rotational inertia about its centre of mass positive semi-definite, its
//! principal moments satisfying the triangle inequality, no inertia without mass, each judged against
//! the body's own largest principal moment (kInertiaTolerance, for rounded entries) plus an absolute floor.
//! Links that never move (the base and what is fixed to it) and links outside the tree below the base are
//! not part of the dynamics and are not judged. `name` names the body (its chain link and lumped links).
void check_moving_body(const KDL::RigidBodyInertia& body, const std::string& name) {
    const double mass = body.getMass();
    const KDL::Vector c = mass > 0.0 ? body.getCOG() : KDL::Vector::Zero();
    const KDL::RotationalInertia about_origin = body.getRotationalInertia();
    Eigen::Matrix3d inertia = Eigen::Map<const Eigen::Matrix3d>(about_origin.data);
    const Eigen::Vector3d com(c.x(), c.y(), c.z());
    inertia -= mass * (com.squaredNorm() * Eigen::Matrix3d::Identity() - com * com.transpose());  // about the CoM
    const Eigen::Vector3d moments =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(0.5 * (inertia + inertia.transpose())).eigenvalues();
    // The shift to the centre of mass cancels m |c|^2 against the origin's inertia: its rounding, some eps
    // times the magnitudes cancelled, is part of the tolerance (a point mass far from its link's origin).
    const double shifted =
        mass * com.squaredNorm() + about_origin.data[0] + about_origin.data[4] + about_origin.data[8];
    const double tolerance = kInertiaTolerance * std::abs(moments[2]) + kInertiaAbsoluteTolerance +
                             64.0 * std::numeric_limits<double>::epsilon() * std::abs(shifted);
    const std::string where = "body of " + name + ": inertia about its centre of mass ";
    const std::string lenient =
        "; a lenient load accepts it (ModelOptions::strict = false; Python strict=False; "
        "the command line's --lenient)";
    const std::string listed = " (principal moments " + number(moments[0]) + ", " + number(moments[1]) + ", " +
                               number(moments[2]) + " kg m^2)";
    if (moments[0] < -tolerance) throw ModelError(where + "is not positive semi-definite" + listed + lenient);
    if (moments[0] + moments[1] < moments[2] - tolerance) {
        throw ModelError(where + "violates the triangle inequality" + listed + lenient);
    }
    if (mass == 0.0 && moments[2] > tolerance) {
        throw ModelError("body of " + name + ": mass is 0 but the inertia is not" + listed + lenient);
    }
}

//! Elements URDF allows once where urdfdom silently reads the first of several (a second <inertial> of
//! 50 kg would be dropped): ModelError naming the element and its parent.
void check_single_elements(const std::string& xml) {
    TiXmlDocument document;
    document.Parse(xml.c_str());
    const TiXmlElement* robot = document.RootElement();
    if (document.Error() || !robot) throw ModelError(std::string("malformed URDF: ") + document.ErrorDesc());
    const auto once = [](const TiXmlElement& parent, std::initializer_list<const char*> names, const std::string& at) {
        for (const char* name : names) {
            const TiXmlElement* first = parent.FirstChildElement(name);
            if (first && first->NextSiblingElement(name)) {
                throw ModelError(at + " has more than one <" + name +
                                 ">: URDF allows one, and only the first would "
                                 "be read");
            }
        }
    };
    for (const TiXmlElement* link = robot->FirstChildElement("link"); link; link = link->NextSiblingElement("link")) {
        const std::string at = "link '" + attribute(*link, "name") + "'";
        once(*link, {"inertial"}, at);
        if (const TiXmlElement* inertial = link->FirstChildElement("inertial")) {
            once(*inertial, {"origin", "mass", "inertia"}, at + " <inertial>");
        }
    }
    for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint;
         joint = joint->NextSiblingElement("joint")) {
        once(*joint,
             {"origin", "parent", "child", "axis", "limit", "dynamics", "mimic", "safety_controller", "calibration"},
             "joint '" + attribute(*joint, "name") + "'");
    }
}

KDL::Frame to_kdl(const urdf::Pose& p) {
    return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                      KDL::Vector(p.position.x, p.position.y, p.position.z));
}

KDL::Vector to_kdl(const urdf::Vector3& v) { return KDL::Vector(v.x, v.y, v.z); }

bool is_movable(const urdf::Joint& j) {
    return j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS || j.type == urdf::Joint::PRISMATIC;
}

//! Pose of a joint's child link in its parent link's frame, for joint position q.
KDL::Frame joint_transform(const urdf::Joint& j, double q) {
    const KDL::Frame origin = to_kdl(j.parent_to_joint_origin_transform);
    const KDL::Vector axis = to_kdl(j.axis);
    switch (j.type) {
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS: return origin * KDL::Frame(KDL::Rotation::Rot(axis, q));
        case urdf::Joint::PRISMATIC: return origin * KDL::Frame(axis * q);
        default:
            // Fixed; floating and planar joints (off the chain only) are locked at their neutral pose,
            // the child at the joint origin, as Pinocchio's reduced models do.
            return origin;
    }
}

//! A link's inertia in its own link frame.
KDL::RigidBodyInertia link_inertia(const urdf::Link& link) {
    if (!link.inertial) return KDL::RigidBodyInertia::Zero();
    const urdf::Inertial& in = *link.inertial;
    const KDL::RigidBodyInertia about_com(in.mass, KDL::Vector::Zero(),
                                          KDL::RotationalInertia(in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz));
    return to_kdl(in.origin) * about_com;
}

std::string read_file(const std::string& path) {
    if (std::filesystem::is_directory(path))
        throw FileNotFoundError("URDF path is a directory, not a file: '" + path + "'");
    std::ifstream file(path, std::ios::binary);
    if (!file) throw FileNotFoundError("URDF file not found or not readable: '" + path + "'");
    std::ostringstream text;
    text << file.rdbuf();
    return text.str();
}

//! A number in an XML text or attribute: the whole text parsed, finite; ModelError naming `where` otherwise.
double xml_number(const char* text, const std::string& where) {
    const std::string value = text ? text : "";
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    const bool whole =
        !value.empty() && end != value.c_str() && std::string(end).find_first_not_of(" \t\n\r") == std::string::npos;
    if (!whole || !std::isfinite(v)) throw ModelError(where + " is not a finite number ('" + value + "')");
    return v;
}

//! rotor_inertia x ratio^2 [kg m^2] of one actuator (`at` names it in the errors): the ratio is
//! mechanicalReduction (ROS) or <drake:gear_ratio value> (the one Drake reads), 1 when neither is given,
//! its sign (a direction in ROS) irrelevant.
double reflected_inertia(const TiXmlElement& actuator, const TiXmlElement& rotor, const std::string& at) {
    const double inertia = xml_number(rotor.Attribute("value"), at + "drake:rotor_inertia value");
    if (inertia < 0.0) throw ModelError(at + "drake:rotor_inertia value " + number(inertia) + " is below 0 kg m^2");
    const TiXmlElement* reduction = actuator.FirstChildElement("mechanicalReduction");
    const TiXmlElement* gear = actuator.FirstChildElement("drake:gear_ratio");
    const double ratio_reduction = reduction ? xml_number(reduction->GetText(), at + "mechanicalReduction") : 1.0;
    const double ratio_gear = gear ? xml_number(gear->Attribute("value"), at + "drake:gear_ratio value") : 1.0;
    if (reduction && gear && ratio_reduction != ratio_gear) {
        throw ModelError(at + "mechanicalReduction " + number(ratio_reduction) + " and drake:gear_ratio " +
                         number(ratio_gear) + " differ: give the gear ratio once");
    }
    const double ratio = reduction ? ratio_reduction : ratio_gear;
    const double reflected = inertia * ratio * ratio;
    if (!(reflected <= kMaxInertia)) {
        throw ModelError(at + "the reflected inertia rotor_inertia x ratio^2 = " + number(reflected) +
                         " kg m^2 is above the bound " + number(kMaxInertia) + " kg m^2");
    }
    return reflected;
}

//! The reflected drive inertia B = rotor_inertia x ratio^2 [kg m^2] (Drake's convention) of every joint
//! whose <transmission> carries a rotor inertia (ROS format; urdfdom does not read transmissions):
//!   <transmission name="t"><joint name="j"/><actuator name="m"><mechanicalReduction>r</mechanicalReduction>
//!   <drake:rotor_inertia value="I"/></actuator></transmission>
//! Transmissions without a rotor inertia (ros_control's alone) are not natmotion's and are skipped.
//! ModelError naming the element: the values (reflected_inertia), a transmission with a rotor inertia for
//! a joint the URDF does not have or for more than one joint or actuator, two of them for one joint.
std::map<std::string, double> transmission_armature(const std::string& xml, const urdf::ModelInterface& urdf) {
    TiXmlDocument document;
    document.Parse(xml.c_str());
    const TiXmlElement* robot = document.RootElement();
    if (document.Error() || !robot) throw ModelError(std::string("malformed URDF: ") + document.ErrorDesc());
    std::map<std::string, double> armature;
    std::map<std::string, std::string> source;  // joint -> the transmission that gave its inertia
    for (const TiXmlElement* t = robot->FirstChildElement("transmission"); t;
         t = t->NextSiblingElement("transmission")) {
        const std::string where = "transmission '" + attribute(*t, "name") + "'";
        const TiXmlElement* actuator = t->FirstChildElement("actuator");
        const TiXmlElement* rotor = nullptr;
        int joints = 0, actuators = 0;
        for (const TiXmlElement* a = actuator; a; a = a->NextSiblingElement("actuator")) {
            ++actuators;
            if (!rotor) rotor = a->FirstChildElement("drake:rotor_inertia");
        }
        if (!rotor) continue;
        for (const TiXmlElement* j = t->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) ++joints;
        if (joints != 1 || actuators != 1) {
            throw ModelError(where +
                             ": a drake:rotor_inertia needs a simple transmission, one joint and one actuator (has " +
                             std::to_string(joints) + " joints, " + std::to_string(actuators) + " actuators)");
        }
        const std::string joint = attribute(*t->FirstChildElement("joint"), "name");
        if (!urdf.getJoint(joint)) throw ModelError(where + ": joint '" + joint + "' is not a joint of the URDF");
        if (source.count(joint)) {
            throw ModelError(where + ": joint '" + joint + "' has a rotor inertia in " + source.at(joint) +
                             " already (one transmission per joint)");
        }
        armature[joint] =
            reflected_inertia(*actuator, *rotor, where + " actuator '" + attribute(*actuator, "name") + "': ");
        source[joint] = where;
    }
    return armature;
}

//! The drives of the loaded model's coordinates: ModelOptions::armature replacing what the
//! transmissions gave (model.armature on entry), and the share the dynamics include.
void set_drive_inertia(RobotModel& model, const ModelOptions& options) {
    const int n = model.dof();
    if (!options.armature.empty()) {
        if (static_cast<int>(options.armature.size()) != n) {
            throw ModelError("ModelOptions.armature has " + std::to_string(options.armature.size()) +
                             " entries, the model has " + std::to_string(n) + " coordinates");
        }
        model.armature = Eigen::Map<const Eigen::VectorXd>(options.armature.data(), n);
    }
    model.armature_scale = options.armature_scale;
    model.dynamics_armature = options.armature_scale * model.armature;
}

// The loader's phases, in the order load_urdf_string runs them: parse and validate the text, choose the base
// and tip, resolve locked and mimic joints, plan the chain's joints, lump the tree into bodies, then fill the
// model (coordinates' limits and dynamics, the KDL chain) and check that every coordinate moves a mass.

//! Phase 1: the URDF parsed and checked (depth, tree, single elements, physical values), and the drives'
//! reflected inertia per joint from its transmissions.
struct ParsedUrdf {
    urdf::ModelInterfaceSharedPtr urdf;
    std::map<std::string, double> drive_inertia;  // joint name -> reflected inertia [kg m^2]

    double drive_inertia_of(const std::string& joint) const {
        const auto it = drive_inertia.find(joint);
        return it == drive_inertia.end() ? 0.0 : it->second;
    }
};

ParsedUrdf parse_and_check(const std::string& xml) {
    check_xml_depth(xml);
    ParsedUrdf parsed{parse_urdf(xml), {}};
    urdf::ModelInterface& urdf = *parsed.urdf;
    if (!urdf.getRoot()) throw ModelError("URDF has no root link");
    try {
        check_tree(urdf);
    } catch (const ModelError&) {
        // A loop is a cycle of urdfdom's shared_ptrs (child_links): break it, or the model leaks.
        for (auto& entry : urdf.links_) {
            entry.second->child_links.clear();
            entry.second->child_joints.clear();
        }
        throw;
    }
    check_single_elements(xml);
    const PhysicsCheck physics;
    for (const auto& entry : urdf.links_) physics.link(*entry.second);
    for (const auto& entry : urdf.joints_) physics.joint(*entry.second, urdf);
    parsed.drive_inertia = transmission_armature(xml, urdf);
    return parsed;
}

//! Phase 2: the base (default the root) and the tip (default the one leaf below the base).
struct ChainEnds {
    std::string base;
    std::string tip;
    urdf::LinkConstSharedPtr base_link;
    std::vector<urdf::JointConstSharedPtr> path;  // base to tip
};

ChainEnds choose_ends(const urdf::ModelInterface& urdf, const ModelOptions& options) {
    ChainEnds ends;
    ends.base = options.base.empty() ? urdf.getRoot()->name : options.base;
    ends.base_link = urdf.getLink(ends.base);
    if (!ends.base_link) throw ModelError("base link '" + ends.base + "' is not in the URDF");
    ends.tip = options.tip;
    if (ends.tip.empty()) {
        std::vector<std::string> leaves;
        std::vector<urdf::LinkConstSharedPtr> stack{ends.base_link};
        while (!stack.empty()) {
            auto link = stack.back();
            stack.pop_back();
            if (link->child_links.empty()) leaves.push_back(link->name);
            for (const auto& c : link->child_links) stack.push_back(c);
        }
        if (leaves.size() != 1) {
            constexpr std::size_t kListed = 10;  // a tree of thousands of leaves gets a readable message
            std::string names;
            for (std::size_t i = 0; i < std::min(leaves.size(), kListed); ++i) {
                names += (names.empty() ? "" : ", ") + leaves[i];
            }
            if (leaves.size() > kListed) names += ", and " + std::to_string(leaves.size() - kListed) + " more";
            throw ModelError("tip link is ambiguous: the links below '" + ends.base + "' end in " +
                             std::to_string(leaves.size()) + " leaves (" + names + "); name one as tip");
        }
        ends.tip = leaves.front();
    }
    if (!urdf.getLink(ends.tip)) throw ModelError("tip link '" + ends.tip + "' is not in the URDF");
    return ends;
}

//! Phase 2, continued (after the locked joints are checked): the joints from base to tip, in order.
void walk_path(const urdf::ModelInterface& urdf, ChainEnds& ends) {
    for (urdf::LinkConstSharedPtr link = urdf.getLink(ends.tip); link->name != ends.base;) {
        if (!link->getParent()) {
            throw ModelError("tip link '" + ends.tip + "' is not below base link '" + ends.base + "'");
        }
        ends.path.insert(ends.path.begin(), link->parent_joint);
        link = link->getParent();
    }
}

//! Phase 3: which joints are locked (named in ModelOptions::locked_positions, or limits lower == upper) and
//! at what position, and whom a mimic joint follows.
class JointResolution {
public:
    //! A mimic joint's root: its leader, followed through mimic joints until one that follows no other (or
    //! is locked), with the multipliers and offsets composed: q = multiplier * q_root + offset.
    struct MimicRoot {
        std::string joint;
        double multiplier = 1.0;
        double offset = 0.0;
    };

    //! Checks each locked joint (in the URDF, within its limits, not floating or planar).
    JointResolution(const urdf::ModelInterface& urdf, const ModelOptions& options)
        : urdf_(urdf), locked_positions_(options.locked_positions) {
        for (const auto& [name, value] : locked_positions_) check_locked(name, value);
    }

    //! Every mimic chain of the file resolves: a cycle is an error wherever it is.
    void check_mimic_chains() const {
        for (const auto& entry : urdf_.joints_) {
            if (entry.second->mimic) mimic_root(*entry.second);
        }
    }

    bool locked(const urdf::Joint& j) const { return locked_positions_.count(j.name) || pinned_by_limits(j); }

    //! A locked joint sits at its named position (default 0); an unnamed mimic joint follows its root
    //! leader's locked position.
    double locked_position(const urdf::Joint& j) const {
        if (j.mimic && !locked_positions_.count(j.name)) {
            const MimicRoot root = mimic_root(j);
            return root.multiplier * named_position(root.joint) + root.offset;
        }
        return named_position(j.name);
    }

    MimicRoot mimic_root(const urdf::Joint& follower) const {
        MimicRoot root{follower.name};
        std::map<std::string, bool> seen{{follower.name, true}};
        for (const urdf::Joint* at = &follower;
             at->mimic && (at == &follower || (!locked_positions_.count(at->name) && !pinned_by_limits(*at)));
             at = urdf_.getJoint(root.joint).get()) {
            root.offset += root.multiplier * at->mimic->offset;
            root.multiplier *= at->mimic->multiplier;
            root.joint = at->mimic->joint_name;
            if (seen[root.joint]) {
                throw ModelError("joint '" + follower.name + "': its mimic leaders form a cycle (through '" +
                                 root.joint + "'): no joint drives them");
            }
            seen[root.joint] = true;
        }
        if (std::abs(root.multiplier) > kMaxMimicFactor || std::abs(root.offset) > kMaxJointPosition) {
            throw ModelError("joint '" + follower.name + "': its mimic chain gives q = " + number(root.multiplier) +
                             " * q_" + root.joint + " + " + number(root.offset) + ", beyond the bounds " +
                             number(kMaxMimicFactor) + " (multiplier) and " + number(kMaxJointPosition) + " (offset)");
        }
        return root;
    }

private:
    //! A joint whose limits coincide (lower == upper) cannot move: it is locked at that position.
    static bool pinned_by_limits(const urdf::Joint& j) {
        return j.limits && j.type != urdf::Joint::CONTINUOUS && is_movable(j) && j.limits->lower == j.limits->upper;
    }

    double named_position(const std::string& name) const {
        const auto it = locked_positions_.find(name);
        if (it != locked_positions_.end()) return it->second;
        const urdf::JointConstSharedPtr j = urdf_.getJoint(name);
        return j && pinned_by_limits(*j) ? j->limits->lower : 0.0;
    }

    void check_locked(const std::string& name, double value) const {
        if (!urdf_.getJoint(name)) throw ModelError("locked joint '" + name + "' is not in the URDF");
        const urdf::Joint& joint = *urdf_.getJoint(name);
        const int type = joint.type;
        const bool limited = (type == urdf::Joint::REVOLUTE || type == urdf::Joint::PRISMATIC) && joint.limits;
        if (limited && (value < joint.limits->lower || value > joint.limits->upper)) {
            throw ModelError("locked joint '" + name + "' at " + number(value) + " is outside its limits [" +
                             number(joint.limits->lower) + ", " + number(joint.limits->upper) + "]");
        }
        if (type == urdf::Joint::FLOATING || type == urdf::Joint::PLANAR) {
            throw ModelError("locked joint '" + name +
                             "' is floating or planar: it is locked at its neutral pose, "
                             "a single position cannot be given");
        }
    }

    const urdf::ModelInterface& urdf_;
    const std::map<std::string, double>& locked_positions_;
};

//! Phase 4: the model's coordinates (movable path joints neither locked nor mimic followers) and the chain's
//! joints (KDL segments), base to tip: the coordinates, and the mimic followers on the path whose root leader
//! is a coordinate (coupled to it); every other follower on the path is locked.
struct ChainPlan {
    //! One joint of the chain (not Data::ChainJoint, the step's kinematic record of a chain joint).
    struct PlannedJoint {
        urdf::JointConstSharedPtr joint;
        int coordinate;
        double multiplier;
        double offset;
    };
    std::vector<std::string> coordinate_names;
    std::map<std::string, int> coordinate_index;
    std::vector<PlannedJoint> joints;
    std::map<std::string, int> body_of_joint;  // joint name -> body (segment index + 1)
    std::vector<std::string> uncoupled_followers;

    int dof() const { return static_cast<int>(coordinate_names.size()); }
    int chain_size() const { return static_cast<int>(joints.size()); }
};

ChainPlan plan_chain(const urdf::ModelInterface& urdf, const ChainEnds& ends, const JointResolution& resolution) {
    ChainPlan plan;
    for (const auto& j : ends.path) {
        if (is_movable(*j) && !j->mimic && !resolution.locked(*j)) {
            plan.coordinate_index[j->name] = plan.dof();
            plan.coordinate_names.push_back(j->name);
        } else if (!is_movable(*j) && j->type != urdf::Joint::FIXED) {
            throw ModelError("joint '" + j->name + "' on the chain is floating or planar");
        }
    }
    for (const auto& j : ends.path) {
        if (plan.coordinate_index.count(j->name)) {
            plan.joints.push_back({j, plan.coordinate_index.at(j->name), 1.0, 0.0});
        } else if (is_movable(*j) && j->mimic && !resolution.locked(*j)) {
            const JointResolution::MimicRoot root = resolution.mimic_root(*j);
            const auto leader = plan.coordinate_index.find(root.joint);
            // multiplier 0: the follower stays at its offset, a locked joint.
            if (leader == plan.coordinate_index.end() || root.multiplier == 0.0) continue;
            plan.joints.push_back({j, leader->second, root.multiplier, root.offset});
        } else {
            continue;
        }
        plan.body_of_joint[j->name] = plan.chain_size();
    }
    for (const auto& [name, joint] : urdf.joints_) {
        if (!joint->mimic || !is_movable(*joint) || resolution.locked(*joint) || plan.body_of_joint.count(name)) {
            continue;
        }
        const JointResolution::MimicRoot root = resolution.mimic_root(*joint);
        if (plan.coordinate_index.count(root.joint) && root.multiplier != 0.0) {
            plan.uncoupled_followers.push_back(name);
        }
    }
    if (plan.dof() == 0) throw ModelError("no movable joint between '" + ends.base + "' and '" + ends.tip + "'");
    // The Data's workspace grows as n^3 (dA/dq, ...): bounded so that a load cannot exhaust memory.
    if (plan.chain_size() > kMaxChainJoints) {
        throw ModelError("the chain from '" + ends.base + "' to '" + ends.tip + "' has " +
                         std::to_string(plan.chain_size()) + " movable joints, more than the bound " +
                         std::to_string(kMaxChainJoints));
    }
    return plan;
}

//! Phase 5: the whole tree below the base, every link assigned to the body that carries it (0 = base,
//! k = after the k-th chain joint) with its pose in that body's frame, and the bodies' lumped inertias.
struct Lumping {
    struct Placement {
        int body;
        KDL::Frame pose_in_body;
    };
    std::map<std::string, Placement> placement;
    std::vector<KDL::RigidBodyInertia> body_inertia;   // index 0 is the base, ignored by the dynamics
    std::vector<std::vector<std::string>> body_links;  // per body, the links it carries (with inertia or not)
    std::vector<std::string> lumped;
    double moving_mass = 0.0;
};

Lumping lump_tree(const urdf::ModelInterface& urdf, const ChainEnds& ends, const ChainPlan& plan,
                  const JointResolution& resolution) {
    std::map<std::string, bool> on_path{{ends.base, true}};
    for (const auto& j : ends.path) on_path[j->child_link_name] = true;
    Lumping lump;
    lump.body_inertia.assign(plan.chain_size() + 1, KDL::RigidBodyInertia::Zero());
    lump.body_links.assign(plan.chain_size() + 1, {});
    lump.placement[ends.base] = {0, KDL::Frame::Identity()};
    std::vector<urdf::LinkConstSharedPtr> stack{ends.base_link};
    while (!stack.empty()) {
        auto link = stack.back();
        stack.pop_back();
        const Lumping::Placement here = lump.placement.at(link->name);
        for (const auto& j : link->child_joints) {
            urdf::LinkConstSharedPtr child = urdf.getLink(j->child_link_name);
            Lumping::Placement placed;
            const auto body = plan.body_of_joint.find(j->name);
            if (body != plan.body_of_joint.end()) {
                placed = {body->second, KDL::Frame::Identity()};
            } else {
                placed = {here.body, here.pose_in_body * joint_transform(*j, resolution.locked_position(*j))};
                if (!on_path.count(child->name) && here.body > 0) lump.lumped.push_back(child->name);
            }
            lump.placement[child->name] = placed;
            const KDL::RigidBodyInertia inertia = link_inertia(*child);
            lump.body_inertia[placed.body] = lump.body_inertia[placed.body] + placed.pose_in_body * inertia;
            lump.body_links[placed.body].push_back(child->name);
            if (placed.body > 0) lump.moving_mass += inertia.getMass();
            stack.push_back(child);
        }
    }
    return lump;
}

//! The strict checks on every moving body, after lumping (check_moving_body).
void check_moving_bodies(const Lumping& lump) {
    for (std::size_t b = 1; b < lump.body_links.size(); ++b) {
        std::string name;
        for (const std::string& link : lump.body_links[b]) name += (name.empty() ? "'" : ", '") + link + "'";
        check_moving_body(lump.body_inertia[b], lump.body_links[b].size() > 1 ? "links " + name : "link " + name);
    }
}

//! Phase 6b: the followers, each coupled mimic joint's limits, friction and drive on its coordinate.
void add_followers(RobotModel& model, const ChainPlan& plan, const ParsedUrdf& parsed) {
    for (const ChainPlan::PlannedJoint& c : plan.joints) {
        if (!c.joint->mimic) continue;
        const urdf::Joint& j = *c.joint;
        const int k = c.coordinate;
        const double m = c.multiplier;
        if (j.type != urdf::Joint::CONTINUOUS && j.limits) {
            const double a = (j.limits->lower - c.offset) / m, b = (j.limits->upper - c.offset) / m;
            const double lower = std::max(model.lower_limits[k], std::min(a, b));
            const double upper = std::min(model.upper_limits[k], std::max(a, b));
            if (lower > upper) {
                throw ModelError("mimic joint '" + j.name + "' (q = " + number(m) + " * q_" + model.joint_names[k] +
                                 " + " + number(c.offset) + "): its limits [" + number(j.limits->lower) + ", " +
                                 number(j.limits->upper) + "] need " + model.joint_names[k] + " in [" +
                                 number(std::min(a, b)) + ", " + number(std::max(a, b)) + "], outside its range [" +
                                 number(model.lower_limits[k]) + ", " + number(model.upper_limits[k]) +
                                 "] (its own limits and those of its other followers): no position satisfies both");
            }
            model.lower_limits[k] = lower;
            model.upper_limits[k] = upper;
        }
        if (j.limits && j.limits->velocity > 0.0) {
            model.velocity_limits[k] = std::min(model.velocity_limits[k], j.limits->velocity / std::abs(m));
        }
        if (j.dynamics) {
            model.urdf_friction[k] += std::abs(m) * j.dynamics->friction;
            model.urdf_damping[k] += m * m * j.dynamics->damping;
        }
        model.armature[k] += m * m * parsed.drive_inertia_of(j.name);  // the follower's drive, felt as m^2 B_f
    }
}

//! Phase 6a: per coordinate its own joint's limits and dynamics, then each follower's, translated to the
//! coordinate (q = (q_f - offset) / m, qd = qd_f / m) and intersected; the follower's friction is felt
//! through the coordinate by virtual work (tau = m tau_f(m qd)): Coulomb |m| f, viscous m^2 d.
void fill_coordinates(RobotModel& model, const ChainPlan& plan, const ParsedUrdf& parsed) {
    const int n = plan.dof();
    model.lower_limits.resize(n);
    model.upper_limits.resize(n);
    model.velocity_limits.resize(n);
    model.effort_limits.resize(n);
    model.urdf_friction.resize(n);
    model.urdf_damping.resize(n);
    model.armature.resize(n);
    for (const ChainPlan::PlannedJoint& c : plan.joints) {
        if (c.joint->mimic) continue;
        const urdf::Joint& j = *c.joint;
        const int k = c.coordinate;
        model.joint_names.push_back(j.name);
        const bool bounded = j.type != urdf::Joint::CONTINUOUS && j.limits;
        model.lower_limits[k] = bounded ? j.limits->lower : -kInf;
        model.upper_limits[k] = bounded ? j.limits->upper : kInf;
        model.velocity_limits[k] = (j.limits && j.limits->velocity > 0.0) ? j.limits->velocity : kInf;
        model.effort_limits[k] = (j.limits && j.limits->effort > 0.0) ? j.limits->effort : kInf;
        for (const auto& [field, value] :
             {std::pair<const char*, double>{"velocity", j.limits ? j.limits->velocity : 1.0},
              {"effort", j.limits ? j.limits->effort : 1.0}}) {
            if (value == 0.0) {
                model.load_warnings.push_back("joint '" + j.name + "': limit " + field + " 0 is read as no " + field +
                                              " limit (many files write 0 for unknown)");
            }
        }
        model.urdf_friction[k] = j.dynamics ? j.dynamics->friction : 0.0;
        model.urdf_damping[k] = j.dynamics ? j.dynamics->damping : 0.0;
        model.armature[k] = parsed.drive_inertia_of(j.name);
    }
    add_followers(model, plan, parsed);
}

//! Phase 6c: the KDL chain, one segment per chain joint, each carrying its lumped body; the last segment
//! ends at the tool frame, the others at their body (child link) frame.
void build_chain(RobotModel& model, const ChainPlan& plan, const Lumping& lump, const std::string& tip,
                 const KDL::Frame& tool) {
    const int n_chain = plan.chain_size();
    model.coupled = n_chain > plan.dof();
    model.chain_multiplier.resize(n_chain);
    model.chain_offset.resize(n_chain);
    const Lumping::Placement tip_placement = lump.placement.at(tip);
    for (int s = 0; s < n_chain; ++s) {
        const urdf::Joint& j = *plan.joints[s].joint;
        model.chain_joint_names.push_back(j.name);
        model.chain_coordinate.push_back(plan.joints[s].coordinate);
        model.chain_multiplier[s] = plan.joints[s].multiplier;
        model.chain_offset[s] = plan.joints[s].offset;
        if (!j.mimic) model.coordinate_chain_joint.push_back(s);

        // Joint frame in the frame of the previous body (the previous segment's tip).
        const Lumping::Placement parent = lump.placement.at(j.parent_link_name);
        const KDL::Frame joint_frame = parent.pose_in_body * to_kdl(j.parent_to_joint_origin_transform);
        KDL::Vector axis = to_kdl(j.axis);
        const double axis_length = std::sqrt(KDL::dot(axis, axis));  // not Norm(): it rounds below 1e-6 to 0
        if (axis_length < 1e-12) throw ModelError("joint '" + j.name + "' has a zero axis");
        axis = axis / axis_length;
        const KDL::Joint::JointType type =
            j.type == urdf::Joint::PRISMATIC ? KDL::Joint::TransAxis : KDL::Joint::RotAxis;
        const KDL::Joint kdl_joint(j.name, joint_frame.p, joint_frame.M * axis, type);
        const KDL::Frame body_to_tip = (s == n_chain - 1) ? tip_placement.pose_in_body * tool : KDL::Frame::Identity();
        model.chain.addSegment(KDL::Segment(j.child_link_name, kdl_joint, joint_frame * body_to_tip,
                                            body_to_tip.Inverse() * lump.body_inertia[s + 1]));
    }
}

//! Phase 7: massless links are allowed (no <inertial>, or mass 0 with zero inertia), but a coordinate none of
//! whose chain joints moves anything would make A(q) singular at every q.
void check_every_coordinate_moves(const RobotModel& model, const ChainPlan& plan, const Lumping& lump) {
    std::vector<bool> coordinate_moves(plan.dof(), false);
    bool moves_inertia = false;
    for (int s = plan.chain_size() - 1; s >= 0; --s) {
        const KDL::RigidBodyInertia& body = lump.body_inertia[s + 1];
        for (double v : body.getRotationalInertia().data) moves_inertia = moves_inertia || v != 0.0;
        moves_inertia = moves_inertia || body.getMass() > 0.0;
        if (moves_inertia) coordinate_moves[plan.joints[s].coordinate] = true;
    }
    for (int k = plan.dof() - 1; k >= 0; --k) {  // the joint nearest the tip first: the one the mass is missing after
        if (!coordinate_moves[k]) {
            throw ModelError("joint '" + model.joint_names[k] +
                             "' moves no mass (no inertial after it): the mass matrix would be singular");
        }
    }
}

}  // namespace

void ModelOptions::validate() const {
    // ModelError "<field> must be <bound>, got <value> <unit>" (the format of validation.hpp).
    const auto fail = [](const std::string& field, const std::string& bound, double value, const char* unit) {
        throw ModelError(field + " must be " + bound + ", got " + validation::number(value) + " " + unit);
    };
    const auto bounded = [&](const std::string& field, double value, double bound, const char* unit) {
        if (!(std::abs(value) <= bound)) fail(field, "finite and |.| <= " + validation::number(bound), value, unit);
    };
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(gravity[i]))
            fail("ModelOptions.gravity[" + std::to_string(i) + "]", "finite", gravity[i], "m/s^2");
    }
    bounded("ModelOptions.gravity (its norm)", gravity.norm(), kMaxGravity, "m/s^2");
    for (int i = 0; i < 3; ++i) {
        bounded("ModelOptions.tool position[" + std::to_string(i) + "]", tool.p[i], kMaxLength, "m");
        for (int j = 0; j < 3; ++j) {
            if (!std::isfinite(tool.M(i, j))) {
                fail("ModelOptions.tool rotation(" + std::to_string(i) + ", " + std::to_string(j) + ")", "finite",
                     tool.M(i, j), "");
            }
        }
    }
    for (const auto& [name, value] : locked_positions) {
        bounded("ModelOptions.locked_positions: locked['" + name + "']", value, kMaxJointPosition, "rad or m");
    }
    for (std::size_t i = 0; i < armature.size(); ++i) {
        if (!(armature[i] >= 0.0 && armature[i] <= kMaxInertia)) {
            fail("ModelOptions.armature[" + std::to_string(i) + "]",
                 "finite in [0, " + validation::number(kMaxInertia) + "]", armature[i], "kg m^2");
        }
    }
    if (!(armature_scale >= 0.0 && armature_scale <= 1.0))
        fail("ModelOptions.armature_scale", "in [0, 1]", armature_scale, "");
}

std::shared_ptr<const RobotModel> load_urdf_string(const std::string& xml, const ModelOptions& options) {
    options.validate();
    const ParsedUrdf parsed = parse_and_check(xml);
    const urdf::ModelInterface& urdf = *parsed.urdf;
    // In the order of the checks' messages: the ends, the locked joints, the path, the mimic chains.
    ChainEnds ends = choose_ends(urdf, options);
    const JointResolution resolution(urdf, options);
    walk_path(urdf, ends);
    resolution.check_mimic_chains();
    const ChainPlan plan = plan_chain(urdf, ends, resolution);
    const Lumping lump = lump_tree(urdf, ends, plan, resolution);
    if (options.strict) check_moving_bodies(lump);

    std::shared_ptr<RobotModel> model(new RobotModel());
    model->robot_name = urdf.getName();
    model->base_link = ends.base;
    model->tip_link = ends.tip;
    model->gravity = options.gravity;
    model->tool = options.tool;
    model->moving_mass = lump.moving_mass;
    model->lumped_links = lump.lumped;
    model->uncoupled_followers = plan.uncoupled_followers;
    fill_coordinates(*model, plan, parsed);
    set_drive_inertia(*model, options);
    build_chain(*model, plan, lump, ends.tip, options.tool);
    check_every_coordinate_moves(*model, plan, lump);
    return model;
}

std::shared_ptr<const RobotModel> load_urdf_file(const std::string& path, const ModelOptions& options) {
    return load_urdf_string(read_file(path), options);
}

void check_configuration(const RobotModel& model, const Eigen::VectorXd& q, const std::string& name) {
    const int n = model.dof();
    if (q.size() != n) throw std::invalid_argument(name + " must have " + std::to_string(n) + " entries");
    for (int i = 0; i < n; ++i) {
        const std::string entry = name + "[" + std::to_string(i) + "]";
        if (!std::isfinite(q[i])) throw std::invalid_argument(entry + " is not finite");
        if (std::abs(q[i]) > kMaxJointPosition) {
            throw std::invalid_argument(entry + " = " + number(q[i]) + " is beyond the bound " +
                                        number(kMaxJointPosition));
        }
        if (q[i] < model.lower_limits[i] || q[i] > model.upper_limits[i]) {
            throw std::invalid_argument(entry + " = " + number(q[i]) + " is outside the joint limits [" +
                                        number(model.lower_limits[i]) + ", " + number(model.upper_limits[i]) + "]");
        }
    }
}

}  // namespace natmotion
