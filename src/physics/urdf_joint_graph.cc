#include "urdf_joint_graph.h"

#include <map>
#include <string>
#include <vector>

#include <tinyxml.h>

#include "lavender/common/error.h"

namespace lavender::physics::detail {

void check_joint_graph(const std::string& xml, const std::filesystem::path& file) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (xml.find('<') == std::string::npos) {
    throw InputError(file.string() + ": not a URDF: no XML element in the file (a URDF is XML with a <robot> element)");
  }
  if (doc.Error()) {
    throw InputError(file.string() + ": <robot>: not a valid URDF: not well-formed XML (line " + std::to_string(doc.ErrorRow()) + ": " +
                     doc.ErrorDesc() + ")");
  }
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) throw InputError(file.string() + ": XML without a <robot> element: not a URDF");

  struct Edge {
    std::string joint, parent;
  };
  std::multimap<std::string, Edge> parents;  // child link -> its joints and parents
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j != nullptr; j = j->NextSiblingElement("joint")) {
    const TiXmlElement* parent = j->FirstChildElement("parent");
    const TiXmlElement* child = j->FirstChildElement("child");
    const char* name = j->Attribute("name");
    const char* p = parent != nullptr ? parent->Attribute("link") : nullptr;
    const char* c = child != nullptr ? child->Attribute("link") : nullptr;
    if (p == nullptr || c == nullptr) continue;
    parents.emplace(c, Edge{name != nullptr ? name : "", p});
  }

  // Depth first up the parents, once over every link: meeting a link still
  // on the path closes a loop through the joint that led to it.
  enum class Mark { kOnPath, kDone };
  std::map<std::string, Mark> marks;
  struct Step {
    std::string link;
    std::multimap<std::string, Edge>::const_iterator next, end;
  };
  for (const auto& [start, unused] : parents) {
    if (marks.count(start) != 0) continue;
    std::vector<Step> path;
    auto enter = [&](const std::string& link) {
      marks[link] = Mark::kOnPath;
      const auto [first, last] = parents.equal_range(link);
      path.push_back({link, first, last});
    };
    enter(start);
    while (!path.empty()) {
      Step& top = path.back();
      if (top.next == top.end) {
        marks[top.link] = Mark::kDone;
        path.pop_back();
        continue;
      }
      const Edge& edge = (top.next++)->second;
      const auto mark = marks.find(edge.parent);
      if (mark == marks.end()) {
        enter(edge.parent);
      } else if (mark->second == Mark::kOnPath) {
        throw InputError(file.string() + ": joint \"" + edge.joint + "\": link \"" + edge.parent +
                         "\" is its own ancestor: a robot's links must form a tree");
      }
    }
  }
}

}  // namespace lavender::physics::detail
