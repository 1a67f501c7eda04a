// The message of any exception a computation may throw (the core's own, std::exception, or
// OCCT's Standard_Failure, which derives from neither), for the reasons of counted fallbacks.
#pragma once

#include <Standard_Failure.hxx>

#include <exception>
#include <string>

namespace tracer {

inline std::string failureMessage(const std::exception_ptr& failure) {
  try {
    std::rethrow_exception(failure);
  } catch (const std::exception& ex) {
    return ex.what();
  } catch (const Standard_Failure& ex) {
    return std::string("OCCT ") + ex.GetMessageString();
  } catch (...) {
    return "unknown failure";
  }
}

}  // namespace tracer
