#pragma once

// The one parallel loop of the package: TBB over independent indices on a chosen number of threads.
#include <cstddef>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace uav_mdp_nav
{
namespace core
{
/// A TBB arena of a fixed number of threads that runs loops over independent indices. Each index is its own task
/// (grain 1: the work per index, a hop or a mission, varies a lot), in no particular order and on any thread, so a
/// body must write only what belongs to its index; a result that is a function of the index alone (its own seeded
/// RandomSource stream, docs/style.md 10) does not depend on the thread count. Build one and reuse it for several
/// loops on the same threads.
class ParallelLoop
{
public:
  /// threads > 0: at most that many; 0 (or less): every core.
  explicit ParallelLoop(int threads) : arena_(threads > 0 ? threads : tbb::this_task_arena::max_concurrency()) {}

  /// Calls body(i) for every i in [0, count) and returns when all are done; an exception thrown by a body is
  /// rethrown here.
  template <typename Body>
  void run(std::size_t count, const Body& body)
  {
    arena_.execute(
        [&]
        {
          tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1),
                            [&](const tbb::blocked_range<std::size_t>& range)
                            {
                              for (std::size_t i = range.begin(); i < range.end(); ++i)
                              {
                                body(i);
                              }
                            });
        });
  }

private:
  tbb::task_arena arena_;
};

/// ParallelLoop(threads).run(count, body): one loop on `threads` threads (0: every core).
template <typename Body>
void parallelFor(std::size_t count, int threads, const Body& body)
{
  ParallelLoop(threads).run(count, body);
}

}  // namespace core
}  // namespace uav_mdp_nav
