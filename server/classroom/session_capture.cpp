#include "server/classroom/session_capture.hpp"

#include "server/live/session_checkpoint.hpp"

namespace psplab::classroom {

nlohmann::json SessionCapture::checkpoint() const { return live::session_checkpoint(*forked, state); }

bool capture_session(live::LiveSession& session, CaptureDone done) {
  auto capture = std::make_shared<SessionCapture>();
  capture->forked = std::make_shared<live::ScenarioStart>();
  capture->state = session.state();
  constexpr const char* kBusy = "the session is busy or stopped; retry shortly";
  auto on_export = [capture, done](const live::Reply& exported) {
    if (!exported.ok) return done(nullptr, exported.error.message);
    capture->export_scenario = exported.body;
    done(capture, "");
  };
  live::LiveSession* target = &session;
  auto on_fork = [target, capture, done, on_export = std::move(on_export)](const live::Reply& r) mutable {
    if (!r.ok) return done(nullptr, r.error.message);
    capture->state.step = r.step;  // the step the robots were copied at
    capture->state.time = r.time;
    if (target->submit(live::ExportScenario{}, std::move(on_export)) != live::SubmitStatus::accepted)
      done(nullptr, kBusy);
  };
  if (session.submit(live::Fork{capture->forked}, std::move(on_fork)) != live::SubmitStatus::accepted) {
    done(nullptr, kBusy);
    return false;
  }
  return true;
}

}  // namespace psplab::classroom
