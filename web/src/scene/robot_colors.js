// Colours of the robots: the main robot and up to three ghosts, the same in 3D and in the plots.

const MAIN = 0xe07a1f;
const GHOSTS = [0x1e6fd9, 0x8e24aa, 0x2a9d3f, 0x00838f];

/** 0xRRGGBB of robot `id` (0 = main, k = ghost k). */
export function robotColor(id) {
  return id === 0 ? MAIN : GHOSTS[(id - 1) % GHOSTS.length];
}

/** "#rrggbb" of robot `id`, for CSS and uPlot. */
export function robotCss(id) {
  return `#${robotColor(id).toString(16).padStart(6, "0")}`;
}
