// easement web page, Transition tab: a transition of another family (clothoid, Bloss, …, GET /api/families)
// beside its polynomial twin — POST /api/compare of a compare spec (the keys of `easement compare SPEC`): the
// figures side by side and the chart of the twin's offset, the curvature and z of both, as the Alignment view
// shows them for every transition of a route (alignment-twins.js).  Closed at first; opening it compares.
import { ApiError, api } from "./api.js";
import { html, latestOnly } from "./common.js";
import { Chart } from "./charts.js";
import { ErrorBinder, field, labelled, readField } from "./fields.js";
import { TWIN_CASES, TWIN_FORMS, TWIN_MARGIN, figuresTable, twinChartBoxes, twinCharts } from "./alignment-twins.js";
import { setPath } from "./alignment-route.js";

/** The compare spec the card starts from: the standard case of docs/families.md. */
const START = { family: "clothoid", length: 100, end_radius: 300, speed_kmh: 100 };
const SAMPLES = 201;

/**
 * Build the card at the end of `container` (the Transition tab's content).
 *
 * @param {HTMLElement} container
 */
export function initDesignerTwin(container) {
  const card = new DesignerTwin();
  container.append(card.box);
  return card;
}

class DesignerTwin {
  constructor() {
    this.spec = { ...START };
    this.families = null;
    this.charts = new Map();
    this.form = html("form", { class: "twin-spec", id: "designer-twin-form", autocomplete: "off", novalidate: true });
    this.general = html("p", { class: "error general", role: "alert", id: "designer-twin-error", hidden: true });
    this.status = html("p", { class: "status", role: "status", id: "designer-twin-status" });
    this.figures = html("table", { class: "al-table twin-figures", id: "designer-twin-figures",
      "aria-label": "The transition and its twin side by side" });
    const { legend, boxes, svgs } = twinChartBoxes("designer-twin");
    this.legend = legend;
    this.svgs = svgs;
    this.result = html("div", { class: "twin-body", hidden: true }, [
      html("div", { class: "table-scroll" }, [this.figures]), legend, ...boxes]);
    this.box = html("details", { class: "card twins-card", id: "designer-twin", "data-state": "off" }, [
      html("summary", {}, [], "Another family beside its polynomial twin (easement compare)"),
      this.form, this.general, this.status, this.result,
    ]);
    this.errors = new ErrorBinder(this.form, this.general, { cant: "cant[0]" });
    this.request = latestOnly(() => this.compute());
    this.renderForm();
    this.box.addEventListener("toggle", () => {
      if (!this.box.open) return;
      if (!this.families) this.loadFamilies();
      this.changed();
    });
    this.form.addEventListener("submit", (event) => event.preventDefault());
    this.form.addEventListener("input", (event) => this.edit(event.target));
    this.form.addEventListener("change", (event) => { if (event.target.tagName === "SELECT") this.edit(event.target, true); });
  }

  async loadFamilies() {
    try {
      this.families = (await api("/api/families")).filter((f) => f.kind !== "polynomial");
      this.renderForm();
    } catch (error) {
      if (!(error instanceof ApiError)) throw error;
    }
  }

  renderForm() {
    const s = this.spec;
    const families = this.families ? this.families.map((f) => [f.name, f.name]) : [[s.family, s.family]];
    const rows = [];
    const add = (text, path, options = {}) => {
      const { el, error } = field(path, { label: text, value: path.startsWith("cant[")
        ? (Array.isArray(s.cant) ? s.cant[Number(path[5])] : undefined) : s[path], ...options });
      rows.push(labelled(text, el, "param"), error);
      return el;
    };
    const family = add("family", "family", { kind: "choice", options: families });
    const law = this.families && this.families.find((f) => f.name === s.family);
    if (law) family.title = `${law.name}: ${law.formula}`;
    add("length L (m)", "length");
    add("start radius (m)", "start_radius", { kind: "radius", placeholder: "∞" });
    add("end radius (m)", "end_radius", { kind: "radius", placeholder: "∞" });
    add("speed (km/h)", "speed_kmh", { placeholder: "100" });
    add("twin's case", "case", { kind: "choice", options: TWIN_CASES, value: s.case ?? "a" });
    add("twin's form", "form", { kind: "choice", options: TWIN_FORMS, value: s.form ?? "bezier" });
    if (s.family === "viennese-bend") {
      add("cant at start (m)", "cant[0]", { placeholder: "0" });
      add("cant at end (m)", "cant[1]", { placeholder: "0" });
      add("rail heads (m)", "rail_head_distance", { placeholder: "1.5" });
      add("CG height (m)", "centre_of_gravity_height", { placeholder: "0" });
    }
    this.form.replaceChildren(html("div", { class: "params twin-params" }, rows));
  }

  /** An input changed: the spec, then (a select that changes the form: the family) the form, then compare. */
  edit(el, select = false) {
    const path = el.dataset && el.dataset.field;
    if (!path) return;
    const value = readField(el);
    if (path.startsWith("cant[")) {
      const cant = Array.isArray(this.spec.cant) ? this.spec.cant : [0, 0];
      cant[Number(path[5])] = value === undefined ? 0 : value;
      if (cant.every((c) => c === 0) && value === undefined) delete this.spec.cant;
      else this.spec.cant = cant;
    } else {
      setPath(this.spec, path, value);
    }
    if (select && path === "family") {
      if (value !== "viennese-bend") {
        for (const k of ["cant", "rail_head_distance", "centre_of_gravity_height"]) delete this.spec[k];
      }
      this.renderForm();
      this.form.querySelector('[data-field="family"]').focus();
    }
    this.changed();
  }

  changed() {
    this.box.dataset.state = "busy";
    this.request();
  }

  async compute() {
    const asked = JSON.stringify(this.spec);
    try {
      const answer = await api("/api/compare", { spec: JSON.parse(asked), samples: SAMPLES });
      if (asked !== JSON.stringify(this.spec)) return;  // a newer request comes
      this.errors.clear();
      this.answer = answer;
      this.draw();
      this.box.dataset.state = "ready";
    } catch (error) {
      if (!(error instanceof ApiError)) throw error;
      if (asked !== JSON.stringify(this.spec)) return;
      this.errors.show(error);
      this.result.classList.toggle("stale", Boolean(this.answer));
      this.box.dataset.state = "invalid";
    }
  }

  draw() {
    const t = this.answer;
    this.result.hidden = false;
    this.result.classList.remove("stale");
    this.status.textContent = `The ${t.family}'s twin: the paper's polynomial with the same end conditions `
      + `(${t.continuity}) and the same length, at ${t.speed_kmh.toFixed(0)} km/h.`;
    figuresTable(this.figures, t);
    twinCharts((el, height) => this.chart(el, height), this.svgs, this.legend, t, `the ${t.family}`);
  }

  chart(el, height) {
    const width = Math.max(360, Math.round(el.getBoundingClientRect().width || 800));
    let chart = this.charts.get(el);
    if (!chart) {
      chart = new Chart(el, { width, height, margin: TWIN_MARGIN });
      this.charts.set(el, chart);
    } else {
      chart.resize(width, height);
    }
    return chart;
  }
}
