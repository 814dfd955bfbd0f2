// What the session plays: the title and description of the scenario it started with or loaded
// last (a demo of the panel's Demos menu, `psplab serve --scenario FILE`), from the hello's config
// and the scenario_loaded event. Hidden for a scenario with neither (the server's default circle).
import { h } from "../panel/dom.js";

export class DemoBanner {
  /** @param {HTMLElement} el */
  constructor(el) {
    this.el = el;
    this.scenario = null;
  }

  /** @param {{name: string, title: string, description: string}} scenario */
  show(scenario) {
    this.scenario = scenario;
    const title = scenario?.title || (scenario?.description ? scenario.name : "");
    this.el.hidden = !title;
    if (!title) return this.el.replaceChildren();
    this.el.dataset.scenario = scenario.name;
    this.el.replaceChildren(h("b", { className: "demo-title" }, title), " ",
      h("span", { className: "demo-description" }, scenario.description));
  }
}
