// Shared by the C++ tests: a check that counts failures and keeps going, and an observer that
// counts the ErrorEvent and WarningEvent of the objects it watches instead of printing them.
#ifndef zooTestSupport_h
#define zooTestSupport_h

#include "vtkCommand.h"
#include "vtkObject.h"

#include <iostream>
#include <string>

namespace zootest
{
// The failed checks of this test so far (a test returns non-zero when there are any).
inline int& Failures()
{
  static int failures = 0;
  return failures;
}

// Reports a failed check as file:line and counts it; returns the condition.
inline bool CheckAt(const char* file, int line, const std::string& what, bool condition)
{
  if (!condition)
  {
    ++Failures();
    std::cerr << file << ":" << line << ": FAILED: " << what << "\n";
  }
  return condition;
}

inline bool CheckAt(
  const char* file, int line, const char*, bool condition, const std::string& what)
{
  return CheckAt(file, line, what, condition);
}

// Counts the errors and warnings of the objects it observes; keeps the last message, and the
// text of all errors and of all warnings (one message a line).
class MessageCounter : public vtkCommand
{
public:
  static MessageCounter* New() { return new MessageCounter; }

  void Execute(vtkObject*, unsigned long event, void* data) override
  {
    this->Last = data ? static_cast<const char*>(data) : "";
    if (event == vtkCommand::ErrorEvent)
    {
      ++this->Errors;
      this->ErrorText += this->Last + "\n";
    }
    else
    {
      ++this->Warnings;
      this->WarningText += this->Last + "\n";
    }
  }

  // Watches both the errors and the warnings of `object`.
  void Observe(vtkObject* object)
  {
    object->AddObserver(vtkCommand::ErrorEvent, this);
    object->AddObserver(vtkCommand::WarningEvent, this);
  }

  void Reset()
  {
    this->Errors = 0;
    this->Warnings = 0;
    this->Last.clear();
    this->ErrorText.clear();
    this->WarningText.clear();
  }

  int Errors = 0;
  int Warnings = 0;
  std::string Last;
  std::string ErrorText;
  std::string WarningText;
};
}

// ZOO_CHECK(condition) or ZOO_CHECK(condition, what): counts a failure and prints file:line and
// `what` (the condition's text when there is no `what`), then goes on.
#define ZOO_CHECK(...) zootest::CheckAt(__FILE__, __LINE__, #__VA_ARGS__, __VA_ARGS__)

#endif
