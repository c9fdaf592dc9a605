#include "crawler/learn/method.hpp"

#include <deque>
#include <stdexcept>
#include <utility>

namespace crawler::learn {

#define CRAWLER_METHOD(f) MethodInfo f();
#include "methods/method_list.inc"
#undef CRAWLER_METHOD

namespace {

// A deque: registering a method never moves the others (findMethod's references stay valid).
std::deque<MethodInfo>& registry() {
  static std::deque<MethodInfo> all = {
#define CRAWLER_METHOD(f) f(),
#include "methods/method_list.inc"
#undef CRAWLER_METHOD
  };
  return all;
}

}  // namespace

const std::deque<MethodInfo>& methods() {
  return registry();
}

void registerMethod(MethodInfo method) {
  if (method.name.empty()) throw std::invalid_argument("registerMethod: a method needs a name");
  if (!method.defaults || !method.make || !method.first_iteration_steps ||
      !method.describe_first_iteration)
    throw std::invalid_argument("registerMethod: method '" + method.name +
                                "' lacks defaults, make, first_iteration_steps or "
                                "describe_first_iteration");
  for (const MethodInfo& m : registry())
    if (m.name == method.name)
      throw std::invalid_argument("registerMethod: a method '" + method.name +
                                  "' is already registered");
  if (method.iteration.empty()) method.iteration = "iteration";
  registry().push_back(std::move(method));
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
