// easement web page, Alignment view: the polynomial twins — every transition of a family beside the paper's
// polynomial with the same end conditions and length (POST /api/compare/alignment, as `easement compare
// ALIGNMENT`): one row per transition, the figures of the chosen one side by side, a chart of the twin's offset,
// the curvature and z of both along the stations, and "Replace with twins", which edits the route (and so its
// downloads) into the one `easement compare --replace` writes.
import { ApiError, api } from "./api.js";
import { extent, fmt, fmtSig, fmtStation, html, latestOnly, svg } from "./common.js";
import { legend } from "./charts.js";
import { say } from "./files.js";
import { clone } from "./alignment-route.js";
import { byElements } from "./alignment-form.js";

export const TWIN_CASES = [["a", "a (G²)"], ["d", "d (G³)"]];
export const TWIN_FORMS = [["bezier", "Bézier"], ["bspline", "B-spline"]];
/** Stations sampled along each transition for the chart. */
const TWIN_SAMPLES = 101;
export const TWIN_MARGIN = { top: 14, right: 18, bottom: 36, left: 78 };

/**
 * The figures of one comparison side by side: [label, unit, spiral value, twin value, key for the test interface,
 * digits]; a single value (the distances, the end differences) has a null spiral value.
 */
function figureRows(t) {
  const sp = t.spiral, tw = t.twin;
  return [
    ["largest lateral distance", "m", null, t.distance.value, "distance", 4],
    ["  certified bound", "m", null, t.distance.bound, "distance_bound", 6],
    ["end points apart", "m", null, t.end_distance, "end_distance", 4],
    ["end bearings (twin − family)", "°", null, t.end_bearing_difference, "end_bearing_difference", 6],
    ["shift Δr", "m", sp.shift, tw.shift, "shift", 4],
    ["x_M", "m", sp.centre_abscissa, tw.centre_abscissa, "centre_abscissa", 4],
    ["max |z|", "m/s³", sp.max_abs_z, tw.max_abs_z, "max_abs_z", 4],
    ["  at s", "m", sp.max_abs_z_station, tw.max_abs_z_station, "max_abs_z_station", 2],
    ["∫z² ds", "m³/s⁶", sp.z_squared_integral, tw.z_squared_integral, "z_squared_integral", 3],
    ["∫z² dt", "m²/s⁵", sp.z_squared_time_integral, tw.z_squared_time_integral, "z_squared_time_integral", 4],
    ["min R", "m", sp.min_radius, tw.min_radius, "min_radius", 2],
  ];
}

/** A table cell of a number: its text in `digits` decimals, its full value in data-value (for the tests). */
function valueCell(value, digits, key = null, role = null) {
  const number = typeof value === "number";
  return html("td", { "data-key": key, "data-role": role, "data-value": number ? value : value ?? "" }, [],
    value === null || value === undefined ? "–" : fmt(value, digits));
}

/**
 * Fill `table` with the figures of comparison `t` (a transition of POST /api/compare or /api/compare/alignment)
 * side by side: family, twin, twin − family; its caption starts with `prefix`.
 */
export function figuresTable(table, t, prefix = "") {
  const th = (text) => html("th", { scope: "col" }, [], text);
  const body = figureRows(t).map(([label, unit, sp, tw, key, digits]) => {
    const both = sp !== null || tw === null || ["shift", "centre_abscissa"].includes(key);
    const diff = typeof sp === "number" && typeof tw === "number" && !key.endsWith("station") ? tw - sp : null;
    return html("tr", { "data-key": key }, [
      html("th", { scope: "row", class: "text" }, [], `${label} (${unit})`),
      both ? valueCell(sp, digits, key, "spiral") : html("td", { class: "none" }, [], ""),
      valueCell(tw, digits, key, both ? "twin" : "both"),
      both ? valueCell(diff, digits, key, "difference") : html("td", { class: "none" }, [], ""),
    ]);
  });
  const twinName = `twin: ${t.form === "bezier" ? "Bézier" : "B-spline"} of degree ${t.twin.degree}, case ${t.case}`
    + (t.twin.shape === null ? "" : `, C = ${fmt(t.twin.shape, 4)}`);
  table.replaceChildren(
    html("caption", {}, [], `${prefix}${t.family}, L = ${fmt(t.length, 3)} m, ${twinName}`),
    html("thead", {}, [html("tr", {}, [th(""), th(t.family), th("twin"), th("twin − family")])]),
    html("tbody", {}, body));
}

/**
 * Chart comparison `t` in the three svgs [offset, curvature, z] along its stations, both curves, each with its
 * data table; `chartFor(el, height)` gives the Chart of an svg, `legendEl` gets the legend, `what` names it.
 */
export function twinCharts(chartFor, [offsetSvg, kappaSvg, zSvg], legendEl, t, what) {
  const s = t.samples;
  const x0 = s.station[0], x1 = s.station[s.station.length - 1];
  const sfmt = (v) => fmtStation(v, 0);
  legend(legendEl, [["twin-family", t.family], ["twin-twin", `twin (case ${t.case}, degree ${t.twin.degree})`]]);
  const draw = (el, height, ylabel, series, unit, scale) => {
    const chart = chartFor(el, height);
    const values = series.flatMap(([, key]) => s[key].map((v) => v * scale));
    const [lo, hi] = extent([...values, 0], 0.08);
    chart.setDomain(x0, x1, lo, hi);
    chart.reset({ xlabel: "station", ylabel, xfmt: sfmt, xticks: 6 });
    chart.hline(0, { class: "grid zero" });
    for (const [cls, key] of series) {
      chart.line(s.station.map((u, i) => [u, s[key][i] * scale]), { class: cls, "data-series": key });
    }
    chart.describe({
      summary: `${ylabel} at the ${s.station.length} stations of ${what}`,
      columns: ["station (m)", ...series.map(([, key]) => `${key} (${unit})`)],
      rows: s.station.map((u, i) => [u, ...series.map(([, key]) => s[key][i] * scale)]),
    });
  };
  draw(offsetSvg, 170, "twin's offset (mm)", [["twin-twin", "offset"]], "mm", 1000);
  draw(kappaSvg, 190, "κ (1/km)", [["twin-family", "curvature"], ["twin-twin", "twin_curvature"]], "1/km", 1000);
  draw(zSvg, 190, "z (m/s³)", [["twin-family", "z"], ["twin-twin", "twin_z"]], "m/s³", 1);
}

/**
 * The legend and the three figures of twinCharts (offset, curvature, z), ids `${prefix}-legend`,
 * `${prefix}-offset`, `${prefix}-curvature`, `${prefix}-z`: {legend, boxes: [figure, ...], svgs: [svg, ...]}.
 */
export function twinChartBoxes(prefix) {
  const boxes = [], svgs = [];
  for (const [name, caption] of [
    ["offset", "The twin's offset from the transition (mm, to the nearest point, + to the left) along the stations."],
    ["curvature", "Curvature of the transition and of its twin (1/km, + turning left)."],
    ["z", "z = v³ dκ/ds of both at the design speed (m/s³)."],
  ]) {
    const id = `${prefix}-${name}`;
    const el = svg("svg", { id, role: "img", "aria-labelledby": `${id}-caption` });
    boxes.push(html("figure", { class: "chart-box" }, [el, html("figcaption", { id: `${id}-caption` }, [], caption)]));
    svgs.push(el);
  }
  return { legend: html("div", { class: "chart-legend", id: `${prefix}-legend` }), boxes, svgs };
}

/** The twins' methods of AlignmentView (alignment-view.js). */
export class TwinPart {
  buildTwins() {
    const select = (id, label, options) => {
      const el = html("select", { id, "aria-label": label },
        options.map(([value, text]) => html("option", { value }, [], text)));
      return el;
    };
    this.twinToggle = html("input", { type: "checkbox", id: "alignment-twins-on" });
    this.twinCase = select("alignment-twin-case", "the twins' case", TWIN_CASES);
    this.twinForm = select("alignment-twin-form", "the twins' form", TWIN_FORMS);
    this.twinReplace = html("button", { type: "button", id: "alignment-twins-replace", disabled: true,
      title: "Replace every transition of a family between a straight and an arc by its twin" }, [],
    "Replace with twins");
    this.twinStatus = html("p", { class: "status", role: "status", id: "alignment-twins-status" });
    this.twinReplaced = html("p", { class: "status", role: "status", id: "alignment-twins-replaced" });
    this.twinTable = html("table", { class: "al-table twin-table", id: "alignment-twins-table",
      "aria-label": "Transitions and their twins" });
    this.twinChoice = select("alignment-twin-choice", "the transition charted", []);
    this.twinFigures = html("table", { class: "al-table twin-figures", id: "alignment-twin-figures",
      "aria-label": "The chosen transition and its twin side by side" });
    let offsetBox, kappaBox, zBox;
    ({ legend: this.twinLegend, boxes: [offsetBox, kappaBox, zBox],
      svgs: [this.twinOffsetSvg, this.twinKappaSvg, this.twinZSvg] } = twinChartBoxes("alignment-twin"));
    this.twinBody = html("div", { class: "twin-body", hidden: true }, [
      html("div", { class: "table-scroll" }, [this.twinTable]),
      html("div", { class: "twin-chosen" }, [
        html("label", { class: "row" }, ["charted", this.twinChoice]),
        html("div", { class: "table-scroll" }, [this.twinFigures]),
      ]),
      this.twinLegend, offsetBox, kappaBox, zBox,
    ]);
    this.twinCard = html("section", { class: "card twins-card", id: "alignment-twins", "data-state": "off",
      "aria-labelledby": "alignment-twins-title" }, [
      html("h2", { id: "alignment-twins-title" }, [], "Polynomial twins"),
      html("div", { class: "twin-controls" }, [
        html("label", { class: "check" }, [this.twinToggle, " compare each transition of a family with its twin"]),
        html("label", {}, ["case ", this.twinCase]), html("label", {}, ["form ", this.twinForm]),
        this.twinReplace,
      ]),
      this.twinReplaced, this.twinStatus, this.twinBody,
    ]);
    this.twinAnswer = null;
    this.twinRequest = latestOnly(() => this.computeTwins());
    this.twinToggle.addEventListener("change", () => this.twinsChanged());
    this.twinCase.addEventListener("change", () => this.twinsChanged());
    this.twinForm.addEventListener("change", () => this.twinsChanged());
    this.twinChoice.addEventListener("change", () => this.drawTwin());
    this.twinReplace.addEventListener("click", () => this.replaceTwins());
    return this.twinCard;
  }

  /** The toggle, case or form changed: compare again (or put the comparison away). */
  twinsChanged() {
    if (!this.twinToggle.checked) {
      this.twinAnswer = null;
      this.twinCard.dataset.state = "off";
      this.twinBody.hidden = true;
      this.twinReplace.disabled = true;
      say(this.twinStatus, "");
      say(this.twinReplaced, "");
      return;
    }
    this.twinCard.dataset.state = "busy";
    this.twinRequest();
  }

  /** After each valid layout: compare its transitions again, if the comparison is on. */
  layoutForTwins() {
    if (this.twinToggle && this.twinToggle.checked) {
      this.twinCard.dataset.state = "busy";
      this.twinRequest();
    }
  }

  /** The route has an error: the twins shown (if any) are the last valid layout's, dimmed. */
  layoutFailedForTwins() {
    if (!this.twinToggle || !this.twinToggle.checked) return;
    this.twinCard.dataset.state = "invalid";
    this.twinBody.classList.add("stale");
    say(this.twinStatus, "The spec has an error (see the form): no comparison of it.", true);
  }

  twinBodyRequest(replace = false) {
    return { spec: clone(this.spec), case: this.twinCase.value, form: this.twinForm.value, samples: TWIN_SAMPLES,
      replace };
  }

  async computeTwins() {
    if (!this.twinToggle.checked || !this.spec) return;
    const asked = JSON.stringify(this.twinBodyRequest());
    try {
      const answer = await api("/api/compare/alignment", this.twinBodyRequest());
      if (asked !== JSON.stringify(this.twinBodyRequest()) || !this.twinToggle.checked) return;  // a newer one comes
      this.twinAnswer = answer;
      this.twinBody.classList.remove("stale");
      this.drawTwins();
      this.twinCard.dataset.state = "ready";
    } catch (error) {
      if (!(error instanceof ApiError)) throw error;
      if (asked !== JSON.stringify(this.twinBodyRequest())) return;
      this.twinCard.dataset.state = "invalid";
      say(this.twinStatus, `No comparison: ${error.message}`, true);
    }
  }

  /** The table of every transition and its twin, and the chosen one's figures and chart. */
  drawTwins() {
    const a = this.twinAnswer;
    const rows = a.transitions;
    this.twinBody.hidden = !rows.length;
    const elements = byElements(this.spec);
    this.twinReplace.disabled = !rows.length || !elements;
    this.twinReplace.title = !elements ? "A route by PIs has no elements to replace: open or write it by elements"
      : "Replace every transition of a family between a straight and an arc by its twin";
    say(this.twinStatus, rows.length
      ? `${rows.length} transition${rows.length === 1 ? "" : "s"} of a family beside ${rows.length === 1 ? "its twin" : "their twins"}: `
        + `case ${a.case} (${a.continuity}), ${a.form === "bezier" ? "Bézier" : "B-spline"}, at ${fmtSig(a.speed_kmh, 5)} km/h.`
      : "No transition of a family in this route (its transitions are the paper's polynomials): nothing to compare.");
    const th = (text) => html("th", { scope: "col" }, [], text);
    const head = html("thead", {}, [html("tr", {}, [
      th("#"), th("family"), th("start"), th("L (m)"), th("R0 (m)"), th("R1 (m)"), th("largest distance (m)"),
      th("end points (m)"), th("Δr (m)"), th("Δr twin (m)"), th("max |z| (m/s³)"), th("twin"), th("∫z² ds (m³/s⁶)"),
      th("twin"),
    ])]);
    const body = html("tbody", {}, rows.map((t) => html("tr", { class: "twin-row", "data-index": t.index }, [
      html("th", { scope: "row" }, [], String(t.index)), html("td", { class: "text" }, [], t.family),
      html("td", {}, [], fmtStation(t.start_station)), valueCell(t.length, 3, "length"),
      valueCell(t.spiral.start_radius, 1, "start_radius"), valueCell(t.spiral.end_radius, 1, "end_radius"),
      valueCell(t.distance.value, 4, "distance"), valueCell(t.end_distance, 4, "end_distance"),
      valueCell(t.spiral.shift, 4, "shift", "spiral"), valueCell(t.twin.shift, 4, "shift", "twin"),
      valueCell(t.spiral.max_abs_z, 4, "max_abs_z", "spiral"), valueCell(t.twin.max_abs_z, 4, "max_abs_z", "twin"),
      valueCell(t.spiral.z_squared_integral, 3, "z_squared_integral", "spiral"),
      valueCell(t.twin.z_squared_integral, 3, "z_squared_integral", "twin"),
    ])));
    this.twinTable.replaceChildren(head, body);
    const before = this.twinChoice.value;
    this.twinChoice.replaceChildren(...rows.map((t) => html("option", { value: String(t.index) }, [],
      `element ${t.index}: ${t.family}, ${fmtStation(t.start_station)} – ${fmtStation(t.end_station)}`)));
    if (rows.some((t) => String(t.index) === before)) this.twinChoice.value = before;
    if (rows.length) this.drawTwin();
  }

  /** The chosen transition: its figures beside its twin's, and the chart of both along the stations. */
  drawTwin() {
    const a = this.twinAnswer;
    const t = a && a.transitions.find((row) => String(row.index) === this.twinChoice.value);
    if (!t) return;
    figuresTable(this.twinFigures, t, `element ${t.index}: `);
    twinCharts((el, height) => this.chart(el, height, TWIN_MARGIN),
      [this.twinOffsetSvg, this.twinKappaSvg, this.twinZSvg], this.twinLegend, t, `element ${t.index}`);
  }

  /** Replace every family transition between a straight and an arc by its twin: the route edited becomes the one
   * the server writes (`easement compare --replace`), and so do its downloads. */
  async replaceTwins() {
    if (!this.spec || !byElements(this.spec)) return;
    this.twinCard.dataset.state = "busy";
    try {
      const answer = await api("/api/compare/alignment", { ...this.twinBodyRequest(true), samples: 2 });
      const { spec, replaced, kept } = answer.replaced;
      this.setSpec(spec);
      say(this.twinReplaced, `Replaced element${replaced.length === 1 ? "" : "s"} ${replaced.join(", ") || "none"} by `
        + `${replaced.length === 1 ? "its twin" : "their twins"} (case ${answer.case}, `
        + `${answer.form === "bezier" ? "Bézier" : "B-spline"})`
        + (kept.length ? `; kept (arc to arc): ${kept.join(", ")}` : "")
        + ". The downloads write the replaced route.");
    } catch (error) {
      if (!(error instanceof ApiError)) throw error;
      this.twinCard.dataset.state = "invalid";
      say(this.twinReplaced, `Not replaced: ${error.message}`, true);
    }
  }
}
