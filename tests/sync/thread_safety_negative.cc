// Must NOT compile under clang++ -Werror=thread-safety: thread_safety_check.py requires that, so
// that the check cannot pass because the annotations expanded to nothing. Never built otherwise.
#include "lcplan/sync/mutex.h"

namespace {

class Counter {
 public:
  void Add() { ++count_; }  // error: writing count_ requires holding mu_

 private:
  lcplan::sync::Mutex mu_;
  int count_ GUARDED_BY(mu_) = 0;
};

}  // namespace

void UseCounter() { Counter().Add(); }
