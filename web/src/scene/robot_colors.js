// Colours of the robots: the main robot and up to four ghosts, the same in 3D and in the plots.
// From the Okabe–Ito palette, which stays apart under protan, deutan and tritan vision, each at
// least 3:1 against white (WCAG 1.4.11); the ghosts' plot lines have a dash pattern of their own too.

const MAIN = 0xd55e00;                                   // vermillion
const GHOSTS = [0x0072b2, 0xcc79a7, 0x009e73, 0x882255]; // blue, reddish purple, bluish green, wine
const DASHES = [[8, 4], [2, 3], [10, 3, 2, 3], [5, 5]];  // [px] on, off… of ghost 1, 2, 3, 4

/** 0xRRGGBB of robot `id` (0 = main, k = ghost k). */
export function robotColor(id) {
  return id === 0 ? MAIN : GHOSTS[(id - 1) % GHOSTS.length];
}

/** "#rrggbb" of robot `id`, for CSS and uPlot. */
export function robotCss(id) {
  return `#${robotColor(id).toString(16).padStart(6, "0")}`;
}

/** The dash pattern of robot `id`'s plot lines [px]: undefined (solid) for the main robot. */
export function robotDash(id) {
  return id === 0 ? undefined : DASHES[(id - 1) % DASHES.length];
}
