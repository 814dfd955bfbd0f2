// Small DOM helpers of the panel: element creation and the result line of a change.

/** h("button", {onclick, title}, "text", child…) */
export function h(tag, attrs = {}, ...children) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === null || v === false) continue;
    if (k.startsWith("on")) el.addEventListener(k.slice(2), v);
    else if (k === "dataset") Object.assign(el.dataset, v);
    else if (k in el && k !== "list") el[k] = v;
    else el.setAttribute(k, v === true ? "" : v);
  }
  for (const c of children.flat()) if (c !== null && c !== undefined && c !== false) el.append(c);
  return el;
}

/** A result line: shows "applied at step N (t = x s)" or the server's error, verbatim. */
export function resultLine(name) {
  return h("div", { className: "result", dataset: { result: name } });
}

/** Fills a result line from a REST reply; `ok` customises the success text. */
export function showResult(line, reply, errorText, ok) {
  line.classList.toggle("ok", reply.ok);
  line.classList.toggle("error", !reply.ok);
  if (!reply.ok) line.textContent = errorText(reply);
  else if (ok) line.textContent = ok(reply.body);
  else if (reply.body && reply.body.step !== undefined)
    line.textContent = `applied at step ${reply.body.step} (t = ${Number(reply.body.time).toFixed(3)} s)`;
  else line.textContent = "done";
  return reply;
}

/** Saves text as a file download. */
export function download(name, text, type = "application/json") {
  const url = URL.createObjectURL(text instanceof Blob ? text : new Blob([text], { type }));
  const a = h("a", { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 5000);
}

/**
 * Calls `use(json, file)` with the JSON of the file chosen in `input`, or shows on `line` why the
 * file is not JSON. The input is cleared, so that choosing the same file again reads it again.
 */
export function onJsonFile(input, line, use) {
  input.addEventListener("change", async () => {
    const f = input.files[0];
    if (!f) return;
    input.value = "";
    let body;
    try {
      body = JSON.parse(await f.text());
    } catch (e) {
      line.className = "result error";
      line.textContent = `${f.name} is not JSON: ${e.message}`;
      return;
    }
    use(body, f);
  });
}
