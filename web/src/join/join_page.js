// The class link's page (/join?class=CODE): a student types a name and gets an own session, forked
// from the teacher's (POST /api/v1/sessions {"name", "class"}); its token goes to the browser's
// storage (page_session.js), so the dashboard and a later visit of this link find the same robot.
const $ = (id) => document.getElementById(id);
const code = new URLSearchParams(location.search).get("class") ?? "";
const classKey = `psplab.class.${code}`;

function say(text, error = false) {
  $("join-message").textContent = text;
  $("join-message").toggleAttribute("data-error", error);
}

/** The dashboard of session `id` (its token is in the storage already). */
const dashboard = (id) => `/?session=${encodeURIComponent(id)}`;

async function offerTheOneWeHave() {
  let id;
  try {
    id = localStorage.getItem(classKey);
  } catch {
    return;
  }
  if (!id) return;
  const r = await fetch(`/api/v1/sessions/${encodeURIComponent(id)}`);
  if (!r.ok) return;  // removed since: join again
  $("join-back-link").href = dashboard(id);
  $("join-back").hidden = false;
}

async function join(event) {
  event.preventDefault();
  const name = $("join-name").value.trim();
  if (!name) return say("Type your name first.", true);
  $("join-button").disabled = true;
  say("Starting your robot…");
  try {
    const r = await fetch("/api/v1/sessions", {
      method: "POST",
      headers: { "content-type": "application/json" },
      body: JSON.stringify({ name, class: code }),
    });
    const body = await r.json();
    if (!r.ok) throw new Error(body.error?.message ?? `the server answered ${r.status}`);
    try {
      localStorage.setItem(`psplab.token.${body.id}`, body.token);
      localStorage.setItem(classKey, body.id);
    } catch {
      return location.assign(body.url);  // no storage: the token travels in the address
    }
    location.assign(dashboard(body.id));
  } catch (e) {
    say(`Could not join: ${e.message}`, true);
    $("join-button").disabled = false;
  }
}

if (!code) say("This link has no class code: ask the teacher for the class link.", true);
$("join-form").addEventListener("submit", join);
offerTheOneWeHave();
