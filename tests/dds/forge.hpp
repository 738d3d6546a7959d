#pragma once
// What a forger on the domain sends in the tests: a scoring result for a task it read, in the
// name of the worker the task went to, every view with the given observations.
#include "services/dds/convert.hpp"
#include "services/dds/types.hpp"

namespace plan3d::test {

inline void writeResultFor(const dds::Writer<plan3d_msgs_msg_dds__ScoringResult_>& w,
                           const plan3d_msgs_msg_dds__ScoringTask_& t, const ViewObservations& every_view) {
  dds::Owned<plan3d_msgs_msg_dds__ScoringResult_> r;
  r->job_ = t.job_;
  r->task_ = t.task_;
  r->first_ = t.first_;
  r->worker_ = dds::dupString(dds::str(t.worker_));
  dds::allocSequence<dds_sequence_plan3d_msgs_msg_dds__ScoredView_, plan3d_msgs_msg_dds__ScoredView_>(
      r->views_, t.views_._length);
  for (uint32_t i = 0; i < t.views_._length; ++i) dds::toMsg(every_view, &r->views_._buffer[i]);
  w.write(*r);
}

}  // namespace plan3d::test
