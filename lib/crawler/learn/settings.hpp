// Method settings: each learning method keeps its settings in a struct of its own, a field list
// (core/fields.hpp: one list of the fields gives their JSON keys, checkpoint order, command-line
// flags and range checks), copyable through the MethodSettings base.
#pragma once

#include <memory>

#include "crawler/core/fields.hpp"

namespace crawler::learn {

class MethodSettings : public core::FieldList {
 public:
  virtual std::unique_ptr<MethodSettings> clone() const = 0;
};

// A settings struct with value semantics: clone() from the copy constructor.
template <class Derived>
class SettingsBase : public MethodSettings {
 public:
  std::unique_ptr<MethodSettings> clone() const override {
    return std::make_unique<Derived>(static_cast<const Derived&>(*this));
  }
};

}  // namespace crawler::learn
