#include "server/classroom/session_keeper.hpp"

#include <cmath>
#include <mutex>

#include "server/classroom/session_capture.hpp"
#include "server/store/store.hpp"

namespace psplab::classroom {

using nlohmann::json;

SessionKeeper::SessionKeeper(KeeperContext context) : context_(std::move(context)) {
  const double period = context_.classroom.get(kMainSessionId).session->view()->simulation.control_period;
  // due a little before the interval, so that what a crash loses (the steps since the last write,
  // plus a scan period and the write) stays within it
  const double due_s =
      std::max(context_.interval_s - 2 * std::chrono::duration<double>(kScanPeriod).count(), context_.interval_s / 2);
  due_steps_ = std::max<std::int64_t>(1, std::llround(due_s / period));
  thread_ = std::thread([this] { run(); });
}

SessionKeeper::~SessionKeeper() {
  std::unique_lock lock(mutex_);
  stopping_ = true;
  changed_.notify_all();
  lock.unlock();
  thread_.join();
  lock.lock();
  changed_.wait(lock, [&] { return in_flight_ == 0; });  // their handlers use this keeper
}

std::vector<Member> SessionKeeper::targets() const { return context_.classroom.all(); }

void SessionKeeper::run() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    lock.unlock();
    for (const Member& t : targets()) checkpoint(t, false);
    keep_class();
    lock.lock();
    changed_.wait_for(lock, kScanPeriod, [&] { return stopping_; });
  }
}

bool SessionKeeper::checkpoint(const Member& t, bool force, Kept done) {
  const std::int64_t now = t.session->state().step;
  const std::uint64_t seq = t.session->last_event_seq();
  {
    const std::lock_guard lock(mutex_);
    Followed& f = followed_[t.id];
    if (forgotten_.contains(t.id) || (f.in_flight && !force)) return false;
    const bool due = f.step < 0 || seq != f.event_seq || now < f.step || now - f.step >= due_steps_;
    if (!force && !due) return false;
    f.in_flight = true;
    ++in_flight_;
  }
  // capture_session's handlers hold no reference to the session (the last one must never be dropped
  // on its own worker): a session that stops first refuses the export, and the checkpoint is dropped.
  store::SessionRecord record{t.id, static_cast<std::int64_t>(t.serial), t.name, t.token_hash, 0, 0, "", ""};
  auto finish = [this, id = t.id, seq, done = std::move(done)](std::optional<std::int64_t> step,
                                                               std::optional<Refusal> failure = {}) {
    {
      const std::lock_guard lock(mutex_);
      Followed& f = followed_[id];
      f.in_flight = false;
      if (step) {
        f.step = *step;
        f.event_seq = seq;
      }
    }
    if (done) done(std::move(failure));  // outside the lock: it may remove the session (forget())
    const std::lock_guard lock(mutex_);
    --in_flight_;
    changed_.notify_all();
  };
  auto on_capture = [this, record, finish](std::shared_ptr<SessionCapture> capture, const std::string&) {
    if (!capture) return finish(std::nullopt);
    std::unique_lock lock(mutex_);
    if (forgotten_.contains(record.id)) {
      lock.unlock();
      return finish(std::nullopt);
    }
    // posted under the lock, so that forget()'s removal is written after it, never before
    context_.writer.post([this, record, capture, finish](store::Store& s) mutable {
      try {
        record.step = capture->state.step;
        record.time = capture->state.time;
        record.checkpoint = capture->checkpoint().dump();
        record.export_scenario = capture->export_scenario.dump();
        s.put_session(record);
        ++written_;
        finish(capture->state.step);
      } catch (const store::StoreError& e) {
        finish(std::nullopt, store_refusal(e));
        throw;  // the writer counts and logs it
      } catch (const std::exception& e) {
        finish(std::nullopt, Refusal{Reason::internal, "", std::string("the session was not kept: ") + e.what(), 0});
        throw;
      }
    });
  };
  return capture_session(*t.session, std::move(on_capture));
}

std::size_t SessionKeeper::checkpoint_all() {
  std::size_t started = 0;
  for (const Member& t : targets()) {
    {  // one under way may hold an older step: wait for it, then take a fresh one
      std::unique_lock lock(mutex_);
      changed_.wait_for(lock, std::chrono::seconds(2), [&] { return !followed_[t.id].in_flight; });
    }
    if (checkpoint(t, true)) ++started;
  }
  {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, std::chrono::seconds(10), [&] { return in_flight_ == 0; });
  }
  keep_class();
  context_.writer.flush();
  return started;
}

void SessionKeeper::keep_now(const Member& member, Kept then) {
  auto once = std::make_shared<std::once_flag>();
  auto run_then = [once, then = std::move(then)](std::optional<Refusal> failure) {
    std::call_once(*once, then, std::move(failure));
  };
  if (!checkpoint(member, true, run_then)) run_then(std::nullopt);  // forgotten meanwhile: nothing to wait for
}

void SessionKeeper::forget(const std::string& id) {
  const std::lock_guard lock(mutex_);
  forgotten_.insert(id);
  context_.writer.post([id](store::Store& s) { s.remove_session(id); });
}

void SessionKeeper::keep_class() {
  const json meta = {{"class_code", context_.classroom.class_code()}, {"gains_locked", context_.classroom.locked()}};
  const json challenge = context_.classroom.challenge().results();
  std::string class_text = meta.dump(), challenge_text = challenge.dump();
  {
    const std::lock_guard lock(mutex_);
    if (class_text != class_state_) {
      class_state_ = class_text;
      context_.writer.post([class_text](store::Store& s) { s.set_meta("class", class_text); });
    }
    if (challenge.value("state", "none") == "done" && challenge_text != challenge_state_) {
      challenge_state_ = challenge_text;
      context_.writer.post([challenge, challenge_text](store::Store& s) {
        s.put_challenge({1, "done", challenge.value("scenario", json()).dump(), challenge_text});  // the class's last
      });
    }
  }
}

}  // namespace psplab::classroom
