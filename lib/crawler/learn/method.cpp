#include "crawler/learn/method.hpp"

#include <stdexcept>

namespace crawler::learn {

#define CRAWLER_METHOD(f) MethodInfo f();
#include "methods/method_list.inc"
#undef CRAWLER_METHOD

const std::vector<MethodInfo>& methods() {
  static const std::vector<MethodInfo> all = {
#define CRAWLER_METHOD(f) f(),
#include "methods/method_list.inc"
#undef CRAWLER_METHOD
  };
  return all;
}

std::vector<std::string> methodNames() {
  std::vector<std::string> out;
  for (const MethodInfo& m : methods()) out.push_back(m.name);
  return out;
}

const MethodInfo& findMethod(const std::string& name) {
  std::string list;
  for (const MethodInfo& m : methods()) {
    if (m.name == name) return m;
    list += (list.empty() ? "" : ", ") + m.name;
  }
  throw std::invalid_argument("unknown method '" + name + "' (expected one of " + list + ")");
}

}  // namespace crawler::learn
