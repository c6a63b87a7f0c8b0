#include "engine/live/session/history_recorder.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace set::session {

HistoryRecorder::HistoryRecorder(size_t nq, size_t estimators, size_t attention_floats, double rate, double seconds) {
  frame_.qpos.assign(nq, 0.0);
  frame_.estimates.assign(estimators, Privileged{});
  frame_.attention.weights.reserve(attention_floats);
  HistoryFrame shape = frame_;
  shape.attention.weights.assign(attention_floats, 0.0f);  // each slot's room for the widest attention
  history_ = std::make_unique<StateHistory>(shape, rate, seconds);
}

void HistoryRecorder::new_episode() {
  pending_marks_ = 0;
  pending_mark_text_[0] = '\0';
  last_event_[0] = '\0';
  last_event_time_ = -1;
}

void HistoryRecorder::mark(HistoryMark kind, const std::string& text) {
  pending_marks_ |= kind;
  const size_t used = std::strlen(pending_mark_text_.data());
  std::snprintf(pending_mark_text_.data() + used, pending_mark_text_.size() - used, "%s%s", used ? "; " : "",
                text.c_str());
}

void HistoryRecorder::event(double t, const std::string& text) {
  last_event_time_ = t;
  std::snprintf(last_event_.data(), last_event_.size(), "%s", text.c_str());
}

void HistoryRecorder::record(const Episode& episode, double start_time, uint64_t number, int attention_estimator,
                             const AttentionSnapshot* attention) {
  const Sim& sim = episode.sim();
  HistoryFrame& f = frame_;
  f.attention_estimator = attention_estimator;
  if (attention) f.attention = *attention;
  std::copy_n(sim.data()->qpos, f.qpos.size(), f.qpos.begin());
  f.time = sim.time() - start_time;
  f.episode = number;
  const TelemetryRow& row = episode.last_row();
  f.driver = episode.driver();
  f.truth = row.truth;
  std::copy(row.estimates.begin(), row.estimates.end(), f.estimates.begin());
  f.state = episode.policy().state();
  std::snprintf(f.skill_phase.data(), f.skill_phase.size(), "%s", episode.policy().skill_phase());
  f.command = episode.command();
  f.reset_triggers = episode.policy().reset_triggers();
  f.event = last_event_;
  f.event_time = last_event_time_;
  f.marks = pending_marks_;
  f.mark_text = pending_mark_text_;
  pending_marks_ = 0;
  pending_mark_text_[0] = '\0';
  history_->record(f);
}

}  // namespace set::session
