#include "object_search_planner/session/planning_session.h"

namespace osp {

std::string viewIdOf(const std::string& object_id, const Viewpoint& v) {
  return v.sample < 0 ? std::string() : object_id + "#" + std::to_string(v.sample);
}

}  // namespace osp
