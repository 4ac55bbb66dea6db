#include "urdf_joint_graph.h"

#include <map>
#include <set>
#include <string>
#include <vector>

#include <tinyxml.h>

#include "lavender/common/error.h"

namespace lavender::physics::detail {

void check_joint_graph(const std::string& xml, const std::filesystem::path& file) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) return;
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) return;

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

  // From each joint, up through every parent: reaching its own child again
  // closes a loop. Each walk visits a link at most once.
  for (const auto& [child, edge] : parents) {
    std::set<std::string> seen;
    std::vector<std::string> todo{edge.parent};
    while (!todo.empty()) {
      const std::string link = todo.back();
      todo.pop_back();
      if (link == child) {
        throw InputError(file.string() + ": joint \"" + edge.joint + "\": link \"" + child +
                         "\" is its own ancestor: a robot's links must form a tree");
      }
      if (!seen.insert(link).second) continue;
      const auto [first, last] = parents.equal_range(link);
      for (auto it = first; it != last; ++it) todo.push_back(it->second.parent);
    }
  }
}

}  // namespace lavender::physics::detail
