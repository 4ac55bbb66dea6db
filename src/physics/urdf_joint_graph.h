// A check of a URDF's joints before urdfdom builds its tree: urdfdom links
// each parent to its children by shared pointers, so joints that close a
// loop (a link its own ancestor) leave a cycle of links that is never freed,
// whatever it reports. The joints are read with urdfdom's own XML parser
// (TinyXML) the way urdfdom reads them: each <joint> of <robot>, its first
// <parent> and <child>.
#pragma once

#include <filesystem>
#include <string>

namespace lavender::physics::detail {

// Throws InputError naming the file, the joint and the loop when the joints'
// parent -> child links contain a cycle; naming the file, the line and
// TinyXML's reason for text that is not XML (a YAML file given as the URDF:
// urdfdom would only say "Error document empty."); and naming the file for
// XML without a <robot> element. A joint without a parent or a child is left
// for urdfdom to report.
void check_joint_graph(const std::string& xml, const std::filesystem::path& file);

}  // namespace lavender::physics::detail
