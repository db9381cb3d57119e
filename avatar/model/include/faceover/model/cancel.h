// faceover/model/cancel.h — stopping a long modelling build from another thread.
//
// The long stages (the RBF conformance's per-vertex evaluation, the pelted texture's
// renders and per-texel blend) call the check between pieces of work of a few tens of
// milliseconds, so a cancel takes effect inside the stage rather than at its end.
//
// Threading: the check is called on the building thread; it must be safe to call there
// (an atomic flag read is the usual one). Errors: BuildCancelled, thrown out of the
// stage; nothing the stage would have returned or written exists.
#pragma once

#include <functional>
#include <string>

#include "faceover/support/error.h"

namespace faceover::model {

/// True = stop now. Empty = never.
using CancelCheck = std::function<bool()>;

/// Thrown by a stage whose CancelCheck said stop.
class BuildCancelled : public Error {
 public:
  using Error::Error;
};

inline void throw_if_cancelled(const CancelCheck& cancel, const char* stage) {
  if (cancel && cancel()) throw BuildCancelled(std::string("build cancelled during ") + stage);
}

}  // namespace faceover::model
