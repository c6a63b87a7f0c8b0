#pragma once
// Runs job(0) … job(count − 1) on `threads` threads (at least one). Each index runs exactly once;
// which thread runs it is not fixed, so a job must write only to its own index's slot. When jobs
// throw, no new index is started and the exception of the lowest such index is rethrown here
// once all threads have stopped (the same one whatever the thread count).
#include <functional>

namespace set {

void parallel_for(int count, int threads, const std::function<void(int)>& job);

}  // namespace set
