// The 3D view by keyboard (the canvas takes the focus): arrows orbit the camera around the robot,
// + and − zoom, 1–3 the preset cameras (isometric, top, side). Other keys, Tab included, go on as
// usual, so the focus never stays trapped in the view.
const STEP = Math.PI / 18;  // [rad] one arrow press: 10°
const ZOOM = 1.2;           // distance factor of one − press (+ divides by it)
const PRESETS = { 1: "iso", 2: "top", 3: "side" };

/** @param {HTMLCanvasElement} canvas  @param {import("./scene_view.js").SceneView} view */
export function cameraKeys(canvas, view) {
  canvas.tabIndex = 0;
  const actions = {
    ArrowLeft: () => view.orbit(-STEP, 0),
    ArrowRight: () => view.orbit(STEP, 0),
    ArrowUp: () => view.orbit(0, -STEP),
    ArrowDown: () => view.orbit(0, STEP),
    "+": () => view.zoom(1 / ZOOM),
    "=": () => view.zoom(1 / ZOOM),
    "-": () => view.zoom(ZOOM),
  };
  canvas.addEventListener("keydown", (e) => {
    if (e.altKey || e.ctrlKey || e.metaKey) return;
    const act = actions[e.key] ?? (PRESETS[e.key] && (() => view.preset(PRESETS[e.key])));
    if (!act) return;
    e.preventDefault();
    act();
  });
}
