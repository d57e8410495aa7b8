// easement web designer: the Alignment view — a whole route from its PIs and its vertical profile.
//
// The form edits an alignment spec (the keys of an `easement alignment` spec file, see
// easement.alignment.spec) held as a plain object; every edit writes it to the URL hash (key "alignment")
// and asks POST /api/alignment to lay the route out, check it and sample it.  The answer is drawn as the
// plan (true to scale), the curvature diagram, z = v³ dκ/dl, the vertical profile and the design-check
// report.  A spec the server refuses keeps the last valid drawing (greyed) and shows the message next to
// the input it names (data-field = the spec path, e.g. "pi[1].radius").
//
// Test hooks: element paths carry data-kind, data-index, data-pi, data-start-station, data-end-station (m);
// key points data-label, data-station; #alignment-status says PASS or FAIL; violation rows
// (.violation-row) carry data-check, data-start-station, data-end-station; a highlighted violation is drawn
// as path.highlight (plan) and rect.highlight-band (station charts) with the same station data; the
// section's data-state is "loading", "busy", "ready" or "invalid"; the plan svg's data-domain is its view,
// "x0 x1 y0 y1" (map m), after every draw.
//
// The plan zooms (wheel or pinch about the pointer, the +/− buttons, "+"/"-" keys about the centre) and pans
// (drag, arrow keys); its view survives edits until "fit" (or 0, Home) or a new spec; choosing a violation
// zooms to it.

import {
  ApiError, Chart, api, copyText, download, exportOutcome, fmt, fmtSig, fmtStation, hashValue, html, latestOnly,
  markUnavailable, niceTicks, openTextFile, setHashValue, svg,
} from "./common.js";

const KIND_CLASS = { line: "el-line", arc: "el-arc", transition: "el-transition", "general transition": "el-general" };
const KIND_NAME = {
  line: "line", arc: "circular arc", transition: "transition (case a/d)",
  "general transition": "general transition (case e)",
};
const CHECK_NAME = {
  minimum_radius: "minimum radius", transition_length: "transition length", comfort: "comfort |z|",
  continuity: "continuity",
};
const PI_TYPES = [
  ["arc", "arc"], ["transition-arc-transition", "transition–arc–transition"], ["transition", "general transition"],
];
const CASES = [["a", "a (G²)"], ["d", "d (G³)"]];
const FORMS = [["bezier", "Bézier"], ["bspline", "B-spline"]];
const VPI_CURVES = [["", "none"], ["parabola", "parabola"], ["polynomial", "polynomial"]];
const NUMBER = /^[-+]?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?$/i;
const STATION = /^([-+]?)(\d+)\+(\d{3}(?:\.\d*)?)$/;
const MARGIN = { top: 26, right: 18, bottom: 38, left: 78 };
// The plan's margins (px); its zoom buttons sit in the top right corner of the frame (see .plan-zoom in style.css).
const PLAN_MARGIN = { top: 14, right: 18, bottom: 40, left: 78 };
const ZOOM_BOX = { width: 36, height: 104 };  // px the zoom buttons cover inside the frame, from its corner
const ZOOM_STEP = 1.5;        // scale factor of one button press or "+"/"-" key
const ZOOM_OUT_LIMIT = 4;     // the view is at most this many times the fitted view
const MIN_SCALE = 0.01;       // m per px at the deepest zoom
const VIOLATION_SCALE = 0.2;  // m per px at least when a violation is shown (a short one keeps its context)

// ------------------------------------------------------------- spec paths
/** The keys of a spec path: "pi[0].entry.length" → ["pi", 0, "entry", "length"]. */
function keys(path) {
  return path.match(/[^.[\]]+/g).map((k) => (/^\d+$/.test(k) ? Number(k) : k));
}

function getPath(object, path) {
  let o = object;
  for (const k of keys(path)) {
    if (o === null || typeof o !== "object") return undefined;
    o = o[k];
  }
  return o;
}

/** Set the value at a spec path (creating tables on the way); undefined removes the key. */
function setPath(object, path, value) {
  const ks = keys(path);
  let o = object;
  for (let i = 0; i < ks.length - 1; i++) {
    if (o[ks[i]] === null || typeof o[ks[i]] !== "object") o[ks[i]] = typeof ks[i + 1] === "number" ? [] : {};
    o = o[ks[i]];
  }
  if (value === undefined) delete o[ks[ks.length - 1]];
  else o[ks[ks.length - 1]] = value;
}

/** The spec value an input holds: a number where the text is one, else the text (the server says what is wrong). */
function readInput(input) {
  if (input.type === "checkbox") return input.checked;
  if (input.dataset.kind === "choice" || input.dataset.kind === "text") return input.value;
  const text = input.value.trim().replace(/^−/, "-");
  if (text === "") return undefined;
  return NUMBER.test(text) ? Number(text) : text;
}

/** A station of the spec (m, or text "km+mmm.mmm") in m, or NaN. */
function stationValue(value) {
  if (typeof value === "number") return value;
  if (typeof value !== "string") return NaN;
  const m = STATION.exec(value.trim());
  if (!m) return NUMBER.test(value.trim()) ? Number(value) : NaN;
  return (m[1] === "-" ? -1 : 1) * (1000 * Number(m[2]) + Number(m[3]));
}

const clone = (value) => JSON.parse(JSON.stringify(value));
const isTable = (value) => value !== null && typeof value === "object" && !Array.isArray(value);

// --------------------------------------------------------------- geometry
/** Every sample of the route in station order: stations, points, κ (1/m), z (m/s³) and the element of each. */
function routeSeries(view) {
  const s = [], e = [], n = [], k = [], z = [], el = [];
  for (const element of view.drawing.elements) {
    element.stations.forEach((station, i) => {
      s.push(station); e.push(element.points[i][0]); n.push(element.points[i][1]);
      k.push(element.curvature[i]); z.push(element.z[i]); el.push(element.index);
    });
  }
  return { s, e, n, k, z, el };
}

/** Index i of the last sample with stations[i] <= s (0 below the first). */
function lastAtOrBefore(stations, s) {
  let lo = 0, hi = stations.length - 1;
  if (s <= stations[0]) return 0;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (stations[mid] <= s) lo = mid; else hi = mid - 1;
  }
  return lo;
}

/** Linear interpolation of the arrays `names` of a series at station s. */
function interpolate(series, s, names) {
  const st = series.s;
  const i = Math.min(lastAtOrBefore(st, s), st.length - 2);
  const j = i + 1;
  const t = st[j] > st[i] ? Math.min(1, Math.max(0, (s - st[i]) / (st[j] - st[i]))) : 0;
  const out = { element: series.el ? series.el[s >= st[j] ? j : i] : null };
  for (const name of names) out[name] = series[name][i] + t * (series[name][j] - series[name][i]);
  return out;
}

/** The map points of the route from station a to b (m), ends interpolated. */
function stretchPoints(series, a, b) {
  const points = [];
  const at = (s) => { const p = interpolate(series, s, ["e", "n"]); return [p.e, p.n]; };
  points.push(at(a));
  for (let i = 0; i < series.s.length; i++) {
    if (series.s[i] > a && series.s[i] < b) points.push([series.e[i], series.n[i]]);
  }
  points.push(at(b));
  return points;
}

/** Positions (sorted, px) moved apart to at least `gap`, each cluster centred on its mean. */
function spread(positions, gap) {
  const out = positions.slice();
  for (let round = 0; round < positions.length; round++) {
    const moved = out.slice();
    let start = 0;
    for (let i = 1; i <= positions.length; i++) {
      if (i < positions.length && moved[i] - moved[i - 1] < gap - 1e-9) continue;
      const count = i - start;
      if (count > 1) {
        const centre = positions.slice(start, i).reduce((a, b) => a + b, 0) / count;
        for (let j = start; j < i; j++) moved[j] = centre + gap * (j - start - 0.5 * (count - 1));
      }
      start = i;
    }
    if (moved.every((v, i) => v === out[i])) break;
    moved.forEach((v, i) => { out[i] = v; });
  }
  return out;
}

/** Place labels (boxes in px) where they overlap neither each other nor the drawing's points. */
class LabelPlacer {
  constructor(bounds, cell = 16) {
    this.bounds = bounds;
    this.cell = cell;
    this.grid = new Map();
    this.boxes = [];
  }

  /** An obstacle point (px); segments are added as points every few px. */
  addPoint(x, y) {
    const key = `${Math.floor(x / this.cell)},${Math.floor(y / this.cell)}`;
    if (!this.grid.has(key)) this.grid.set(key, []);
    this.grid.get(key).push([x, y]);
  }

  /** A polyline obstacle; only its segments near the bounds count (a zoomed plan reaches far outside them). */
  addPolyline(points, step = 5) {
    const b = this.bounds, m = 20;
    for (let i = 0; i < points.length; i++) {
      const [x, y] = points[i];
      const [u, v] = i + 1 < points.length ? points[i + 1] : [x, y];
      if (Math.max(x, u) < b.x0 - m || Math.min(x, u) > b.x1 + m || Math.max(y, v) < b.y0 - m
        || Math.min(y, v) > b.y1 + m) continue;
      this.addPoint(x, y);
      if (i + 1 < points.length) {
        const count = Math.floor(Math.hypot(u - x, v - y) / step);
        for (let j = 1; j < count; j++) this.addPoint(x + (u - x) * j / count, y + (v - y) * j / count);
      }
    }
  }

  addBox(box) { this.boxes.push(box); }

  cost(box) {
    const b = this.bounds;
    if (box.x0 < b.x0 + 2 || box.x1 > b.x1 - 2 || box.y0 < b.y0 + 2 || box.y1 > b.y1 - 2) return Infinity;
    let cost = 0;
    for (const other of this.boxes) {
      if (box.x0 < other.x1 + 3 && other.x0 < box.x1 + 3 && box.y0 < other.y1 + 2 && other.y0 < box.y1 + 2) cost += 100;
    }
    const m = 3;
    for (let cx = Math.floor((box.x0 - m) / this.cell); cx <= Math.floor((box.x1 + m) / this.cell); cx++) {
      for (let cy = Math.floor((box.y0 - m) / this.cell); cy <= Math.floor((box.y1 + m) / this.cell); cy++) {
        for (const [x, y] of this.grid.get(`${cx},${cy}`) || []) {
          if (x > box.x0 - m && x < box.x1 + m && y > box.y0 - m && y < box.y1 + m) cost += 1;
        }
      }
    }
    return cost;
  }

  /** The first candidate box that collides with nothing, else the least colliding one; it is kept. */
  place(candidates) {
    let best = null, bestCost = Infinity;
    for (const box of candidates) {
      const c = this.cost(box);
      if (c < bestCost) { best = box; bestCost = c; }
      if (c === 0) break;
    }
    if (best) this.boxes.push(best);
    return best;
  }
}

/** The decimals that tell equally spaced ticks apart (0 for 100, 1 for 2.5, 2 for 0.25, ...). */
function tickDecimals(ticks) {
  const step = ticks.length > 1 ? Math.abs(ticks[1] - ticks[0]) : 1;
  for (let d = 0; d < 4; d++) if (Math.abs(Math.round(step * 10 ** d) - step * 10 ** d) < 1e-6) return d;
  return 4;
}

const textWidth = (text, size = 11) => text.length * size * 0.6 + 6;
const niceLength = (target) => {
  const power = Math.pow(10, Math.floor(Math.log10(target)));
  return [1, 2, 5, 10].map((f) => f * power).filter((v) => v <= target).pop() || power;
};

// ---------------------------------------------------------------- the view
/**
 * Build the Alignment view in its <section> and open the spec of the URL hash (or the example road).
 *
 * @param {HTMLElement} section - the empty #alignment-view section (a 2-column grid).
 */
export function initAlignment(section) {
  const view = new AlignmentView(section);
  view.start();
  return view;
}

class AlignmentView {
  constructor(section) {
    this.section = section;
    this.spec = null;        // the spec being edited
    this.result = null;      // the last valid answer of /api/alignment
    this.series = null;      // routeSeries(this.result)
    this.error = null;       // the ApiError of the current spec, or null
    this.selected = null;    // key of the highlighted violation
    this.planView = null;    // the user's plan view {cx, cy, scale} (m, m, m per px), or null: the whole route
    this.planFit = null;     // the fitted view of the last drawn plan, {cx, cy, scale}
    this.drag = null;        // a pan in progress: {id, x, y (client px), view, moved}
    this.planFrame = 0;      // a pending requestAnimationFrame of the plan, or 0
    this.requested = 0;      // edits asked for, to know when the last answer is in
    this.stashes = new WeakMap();  // per PI table: keys put aside when its type changed
    this.profileStash = null;
    this.uid = 0;
    this.build();
    this.request = latestOnly(() => this.compute());
  }

  // ------------------------------------------------------------------ DOM
  build() {
    const s = this.section;
    s.classList.add("alignment");
    s.dataset.state = "loading";
    const button = (text, attrs = {}) => html("button", { type: "button", ...attrs }, [], text);

    this.openButton = button("Open…", { title: "Open an alignment spec file (.toml or .json)" });
    this.saveToml = button("Save TOML", { title: "Save the spec as a TOML file" });
    this.saveJson = button("Save JSON", { title: "Save the spec as a JSON file" });
    this.exampleButton = button("Load example", { title: "Open the example road at 100 km/h" });
    this.linkButton = button("Copy link", { title: "Copy a link that reopens this alignment" });
    this.fileStatus = html("p", { class: "status", role: "status", id: "alignment-file-status" });
    this.general = html("p", { class: "error general", role: "alert", id: "alignment-error", hidden: true });

    this.routeFields = html("fieldset", {}, [html("legend", {}, [], "Route and design criteria")]);
    this.minRadiusNote = html("p", { class: "case-note", id: "alignment-rmin-note" });
    this.pointFields = html("fieldset", {}, [html("legend", {}, [], "Start and end points (m)")]);
    this.piTable = html("table", { class: "al-table pi-table", "aria-label": "PIs" });
    this.addPiButton = button("Add PI", { title: "Add a PI before the end point", "data-action": "add-pi" });
    this.piFields = html("fieldset", {}, [
      html("legend", {}, [], "PIs (points of intersection)"),
      html("div", { class: "table-scroll" }, [this.piTable]),
      html("div", { class: "row-buttons" }, [this.addPiButton]),
    ]);
    this.profileToggle = html("input", { type: "checkbox", id: "alignment-profile-on", "data-structural": "profile" });
    this.vpiTable = html("table", { class: "al-table vpi-table", "aria-label": "VPIs" });
    this.addVpiButton = button("Add VPI", { title: "Add a VPI after the last one", "data-action": "add-vpi" });
    this.profileBody = html("div", {}, [
      html("div", { class: "table-scroll" }, [this.vpiTable]),
      html("div", { class: "row-buttons" }, [this.addVpiButton]),
    ]);
    this.profileFields = html("fieldset", {}, [
      html("legend", {}, [], "Vertical profile"),
      html("label", { class: "check" }, [this.profileToggle, " the route has a vertical profile"]),
      this.profileBody,
    ]);

    this.exportButtons = html("div", { class: "exports", id: "alignment-exports" },
      [["dxf", "DXF"], ["ifc", "IFC"], ["landxml", "LandXML"], ["csv", "CSV"], ["json", "JSON"], ["svg", "SVG"],
        ["png", "PNG"]].map(([f, text]) => button(text, { "data-format": f, title: `Download the route as ${text}` })));
    this.intervalInput = html("input", { id: "alignment-csv-interval", inputmode: "decimal", value: "20" });
    this.exportStatus = html("p", { class: "status", role: "status", id: "alignment-export-status" });
    const exportFields = html("fieldset", {}, [
      html("legend", {}, [], "Export"),
      this.exportButtons,
      this.exportStatus,  // right below the buttons, so that what became of a press is seen beside it
      html("label", { class: "row" }, ["CSV setting-out interval (m)", this.intervalInput]),
    ]);

    this.form = html("form", { class: "sidebar", id: "alignment-form", autocomplete: "off", novalidate: true }, [
      html("div", { class: "toolbar" },
        [this.openButton, this.saveToml, this.saveJson, this.exampleButton, this.linkButton]),
      this.fileStatus, this.general, this.routeFields, this.pointFields, this.piFields, this.profileFields,
      exportFields,
    ]);
    this.buildRouteFields();

    // Content: the check report, then the charts, then the tables.
    this.status = html("span", { id: "alignment-status", class: "badge" }, [], "…");
    this.statusNote = html("span", { class: "status-note" });
    this.staleNote = html("p", { class: "stale-note", hidden: true }, [],
      "The spec has an error (see the form): this is the last valid layout.");
    this.checkNumbers = html("div", { class: "check-numbers" });
    this.violations = html("div", { class: "violations", id: "alignment-violations" });
    this.report = html("section", { class: "card checks-card", "aria-labelledby": "alignment-checks-title" }, [
      html("h2", { id: "alignment-checks-title" }, [
        html("span", {}, [html("span", { class: "route-name" }), " — design checks"]),
        html("span", { class: "status-line" }, [this.status, this.statusNote]),
      ]),
      this.staleNote, this.checkNumbers, this.violations,
    ]);

    const figure = (id, caption) => {
      const el = svg("svg", { id, role: "img", "aria-labelledby": `${id}-caption` });
      const box = html("figure", { class: "chart-box" }, [el, html("figcaption", { id: `${id}-caption` }, [], caption)]);
      return [box, el];
    };
    [this.planBox, this.planSvg] = figure("alignment-plan",
      "Plan, true to scale (map coordinates): the elements coloured by type, the tangent polygon through the PIs " +
      "and the key points with their stations. Wheel or +/− zooms, dragging or the arrow keys pan, 0 or Home " +
      "shows the whole route.");
    this.planSvg.setAttribute("tabindex", "0");
    this.planSvg.setAttribute("aria-keyshortcuts", "+ - ArrowLeft ArrowRight ArrowUp ArrowDown 0 Home");
    const zoomButton = (text, action, label) => html("button", {
      type: "button", class: "icon", "data-zoom": action, "aria-label": label, title: label,
    }, [], text);
    this.zoomControls = html("div", { class: "plan-zoom", role: "group", "aria-label": "Plan zoom", hidden: true }, [
      zoomButton("+", "in", "Zoom in on the plan"), zoomButton("−", "out", "Zoom out of the plan"),
      zoomButton("fit", "fit", "Show the whole route"),
    ]);
    this.planBox.classList.add("plan-box");
    this.planSvg.after(this.zoomControls);
    this.planLegend = html("div", { class: "plan-legend", id: "alignment-plan-legend" });
    this.planSvg.after(this.planLegend);
    [this.kappaBox, this.kappaSvg] = figure("alignment-curvature",
      "Curvature diagram κ(station), 1/km, + turning left; the dashed lines are ±1/R_min.");
    [this.zBox, this.zSvg] = figure("alignment-z",
      "Lateral change of acceleration z = v³ dκ/dl along the route, against the comfort limit.");
    [this.profileBox, this.profileSvg] = figure("alignment-profile",
      "Vertical profile: elevation against station, the grade lines through the VPIs and the vertical curves " +
      "(vertical scale exaggerated).");
    this.tables = html("div", { class: "numbers", id: "alignment-tables" });
    this.charts = html("div", { class: "al-charts" }, [this.planBox, this.kappaBox, this.zBox, this.profileBox]);
    this.content = html("div", { class: "content" }, [this.report, this.charts, this.tables]);
    s.replaceChildren(this.form, this.content);
    markUnavailable(s);  // the formats the designer has already found this server cannot write
    this.tooltip = document.getElementById("tooltip");

    this.wire();
  }

  /** A text input for a spec path, with its error slot; `label` names it for assistive technology. */
  input(path, label, { kind = "number", placeholder = null, cls = null } = {}) {
    const id = `al-input-${++this.uid}`;
    const el = html("input", {
      id, class: cls, "data-field": path, "data-kind": kind, placeholder,
      inputmode: kind === "number" ? "decimal" : null, "aria-describedby": `${id}-error`,
      "aria-label": label, spellcheck: "false",
    });
    const value = getPath(this.spec || {}, path);
    el.value = value === undefined || value === null ? "" : String(value);
    const error = html("span", { class: "field-error", id: `${id}-error`, "data-error-for": path });
    return [el, error];
  }

  /** A select for a spec path; `structural` selects re-draw the form when they change. */
  select(path, label, options, { structural = null, value = undefined, fallback = "" } = {}) {
    const id = `al-input-${++this.uid}`;
    const el = html("select", {
      id, "data-field": path, "data-kind": "choice", "aria-label": label, "aria-describedby": `${id}-error`,
      "data-structural": structural,
    }, options.map(([v, text]) => html("option", { value: v }, [], text)));
    const current = value !== undefined ? value : getPath(this.spec || {}, path);
    el.value = current === undefined || current === null ? fallback : String(current);
    if (el.selectedIndex < 0) {  // a value the list does not know: keep it, the server explains
      el.appendChild(html("option", { value: String(current) }, [], String(current)));
      el.value = String(current);
    }
    const error = html("span", { class: "field-error", id: `${id}-error`, "data-error-for": path });
    return [el, error];
  }

  buildRouteFields() {
    const rows = [
      ["name", "name", "text"],
      ["start_station", "start station (m or km+mmm)", "station"],
      ["speed_kmh", "design speed (km/h)", "number"],
      ["e_max", "e_max, superelevation", "number"],
      ["f_max", "f_max, side friction", "number"],
      ["comfort_limit", "comfort limit |z| (m/s³)", "number"],
    ];
    this.routeInputs = {};
    for (const [path, label, kind] of rows) {
      const placeholder = { comfort_limit: "0.6", start_station: "0+000" }[path] ?? null;
      const [el, error] = this.input(path, label, { kind, placeholder });
      el.removeAttribute("aria-label");
      const text = html("span", {}, [], label);
      this.routeFields.append(html("label", { class: "row" }, [text, el]), error);
      this.routeInputs[path] = { el, error, text };
    }
    this.routeFields.append(this.minRadiusNote);
    const ends = html("div", { class: "ends" });
    for (const end of ["start", "end"]) {
      const box = html("fieldset", { class: "end" }, [html("legend", {}, [], end === "start" ? "Start (POB)" : "End (POE)")]);
      for (const axis of ["easting", "northing"]) {
        const [el, error] = this.input(`${end}.${axis}`, `${end} ${axis} (m)`);
        el.removeAttribute("aria-label");
        box.append(html("label", {}, [`${axis} (m)`, el]), error);
      }
      ends.append(box);
    }
    this.pointFields.append(ends);
  }

  /** Fill the form from this.spec: the fixed inputs' values, and the PI and VPI tables anew. */
  renderForm() {
    const spec = this.spec;
    // The speed may be given in m/s (speed) instead of km/h (speed_kmh).
    const speed = this.routeInputs.speed_kmh;
    const inMs = spec.speed !== undefined && spec.speed_kmh === undefined;
    const path = inMs ? "speed" : "speed_kmh";
    speed.el.dataset.field = path;
    speed.error.dataset.errorFor = path;
    speed.text.textContent = inMs ? "design speed (m/s)" : "design speed (km/h)";
    for (const input of this.form.querySelectorAll("fieldset input[data-field]")) {
      if (input.closest("table")) continue;
      const value = getPath(spec, input.dataset.field);
      input.value = value === undefined || value === null ? "" : String(value);
    }
    this.renderPis();
    this.renderVpis();
  }

  renderPis() {
    const pis = Array.isArray(this.spec.pi) ? this.spec.pi : [];
    const head = html("thead", {}, [html("tr", {}, [
      html("th", { scope: "col" }, [], "PI"), html("th", { scope: "col" }, [], "easting (m)"),
      html("th", { scope: "col" }, [], "northing (m)"),
      html("th", { scope: "col" }, [html("span", { class: "sr-only" }, [], "move, insert, remove")]),
    ])]);
    const bodies = pis.map((pi, i) => this.piRows(pi, i, pis.length));
    if (!pis.length) {
      bodies.push(html("tbody", {}, [html("tr", {}, [html("td", { colspan: 4, class: "empty" }, [],
        "No PIs: the route is one straight line. Add a PI to bend it.")])]));
    }
    this.piTable.replaceChildren(head, ...bodies);
  }

  piRows(pi, i, count) {
    const p = `pi[${i}]`;
    const errors = [];
    const cell = (path, label) => {
      const [el, error] = this.input(path, label);
      errors.push(error);
      return html("td", {}, [el]);
    };
    const act = (text, action, label, disabled = false) => html("button", {
      type: "button", class: "icon", "data-action": action, "data-index": i, "aria-label": label, title: label,
      disabled,
    }, [], text);
    const main = html("tr", { class: "pi-main" }, [
      html("th", { scope: "row", class: "index" }, [], String(i)),
      cell(`${p}.easting`, `PI ${i} easting (m)`),
      cell(`${p}.northing`, `PI ${i} northing (m)`),
      html("td", { class: "row-actions" }, [
        act("↑", "pi-up", `Move PI ${i} up`, i === 0),
        act("↓", "pi-down", `Move PI ${i} down`, i === count - 1),
        act("+", "pi-insert", `Insert a PI after PI ${i}`),
        act("✕", "pi-remove", `Remove PI ${i}`),
      ]),
    ]);
    const params = html("div", { class: "params" });
    const param = (label, [el, error], span = 1) => {
      errors.push(error);
      el.removeAttribute("aria-label");
      params.append(html("label", { class: `param span-${span}` }, [html("span", {}, [], label), el]));
    };
    const table = isTable(pi) ? pi : {};
    const general = table.type === "transition";
    param("type", this.select(`${p}.type`, `PI ${i} type`, PI_TYPES, { structural: "pi-type" }), general ? 2 : 3);
    if (general) {
      param("form", this.select(`${p}.form`, `PI ${i} form`, FORMS, { fallback: "bezier" }), 2);
      const tangents = table.t1 !== undefined || table.t2 !== undefined;
      const solve = html("select", { "data-structural": "pi-solve", "data-index": i, id: `al-input-${++this.uid}` },
        [["min_radius", "smallest radius"], ["tangents", "tangent lengths t1, t2"]]
          .map(([v, text]) => html("option", { value: v }, [], text)));
      solve.value = tangents ? "tangents" : "min_radius";
      params.append(html("label", { class: "param span-2" }, [html("span", {}, [], "given"), solve]));
      if (tangents) {
        param("t1 (m)", this.input(`${p}.t1`, `PI ${i} t1 (m)`));
        param("t2 (m)", this.input(`${p}.t2`, `PI ${i} t2 (m)`));
      } else {
        param("min radius (m)", this.input(`${p}.min_radius`, `PI ${i} smallest radius (m)`), 2);
      }
    } else {
      param("radius (m)", this.input(`${p}.radius`, `PI ${i} radius (m)`));
    }
    if (table.type === "transition-arc-transition") {
      for (const end of ["entry", "exit"]) {
        const t = `${p}.${end}`;
        const heading = html("div", { class: "param-group span-4" }, [], `${end} transition`);
        params.append(heading);
        if (end === "exit") {
          const same = html("input", {
            type: "checkbox", "data-structural": "pi-exit", "data-index": i, id: `al-input-${++this.uid}`,
          });
          same.checked = !isTable(table.exit);
          heading.append(html("label", { class: "check inline" }, [same, "same as entry"]));
          if (same.checked) continue;
        }
        param("length (m)", this.input(`${t}.length`, `PI ${i} ${end} length (m)`));
        param("case", this.select(`${t}.case`, `PI ${i} ${end} case`, CASES, { fallback: "a" }));
        param("form", this.select(`${t}.form`, `PI ${i} ${end} form`, FORMS, { fallback: "bezier" }));
        param("shape C", this.input(`${t}.shape`, `PI ${i} ${end} shape C`, { placeholder: "0.5" }));
      }
    }
    return html("tbody", { class: "pi-row", "data-pi": i }, [
      main,
      html("tr", { class: "pi-detail" }, [html("td", {}), html("td", { colspan: 3 }, [params])]),
      html("tr", { class: "error-row" }, [html("td", { colspan: 4 }, errors)]),
    ]);
  }

  renderVpis() {
    const profile = this.spec.profile;
    const on = profile !== undefined;
    this.profileToggle.checked = on;
    this.profileBody.hidden = !on;
    if (!on) { this.vpiTable.replaceChildren(); return; }
    const vpis = isTable(profile) && Array.isArray(profile.vpi) ? profile.vpi : [];
    const head = html("thead", {}, [html("tr", {}, [
      html("th", { scope: "col" }, [], "VPI"), html("th", { scope: "col" }, [], "station"),
      html("th", { scope: "col" }, [], "elevation (m)"), html("th", { scope: "col" }, [], "curve"),
      html("th", { scope: "col" }, [], "length (m)"),
      html("th", { scope: "col" }, [html("span", { class: "sr-only" }, [], "insert, remove")]),
    ])]);
    const bodies = vpis.map((vpi, i) => {
      const p = `profile.vpi[${i}]`;
      const errors = [];
      const cell = ([el, error]) => { errors.push(error); return html("td", {}, [el]); };
      const table = isTable(vpi) ? vpi : {};
      const end = i === 0 || i === vpis.length - 1;
      const curve = this.select(`${p}.curve`, `VPI ${i} vertical curve`, VPI_CURVES, { structural: "vpi-curve" });
      if (end && !table.curve) curve[0].disabled = true;
      const length = this.input(`${p}.length`, `VPI ${i} curve length (m)`);
      if (!table.curve && table.length === undefined) length[0].disabled = true;
      const act = (text, action, label, disabled = false) => html("button", {
        type: "button", class: "icon", "data-action": action, "data-index": i, "aria-label": label, title: label,
        disabled,
      }, [], text);
      return html("tbody", { class: "vpi-row", "data-vpi": i }, [
        html("tr", {}, [
          html("th", { scope: "row", class: "index" }, [], String(i)),
          cell(this.input(`${p}.station`, `VPI ${i} station (m or km+mmm)`, { kind: "station" })),
          cell(this.input(`${p}.elevation`, `VPI ${i} elevation (m)`)),
          cell(curve), cell(length),
          html("td", { class: "row-actions" }, [
            act("+", "vpi-insert", `Insert a VPI after VPI ${i}`, i === vpis.length - 1),
            act("✕", "vpi-remove", `Remove VPI ${i}`, vpis.length <= 2),
          ]),
        ]),
        html("tr", { class: "error-row" }, [html("td", { colspan: 6 }, errors)]),
      ]);
    });
    this.vpiTable.replaceChildren(head, ...bodies);
  }

  // ---------------------------------------------------------------- events
  wire() {
    this.form.addEventListener("submit", (event) => event.preventDefault());
    this.form.addEventListener("input", (event) => {
      const el = event.target;
      if (!el.dataset || !el.dataset.field || el.dataset.structural || !this.spec) return;
      setPath(this.spec, el.dataset.field, readInput(el));
      this.changed();
    });
    this.form.addEventListener("change", (event) => {
      const el = event.target;
      if (el.dataset && el.dataset.structural && this.spec) this.structural(el);
    });
    this.form.addEventListener("click", (event) => {
      const button = event.target.closest("button[data-action]");
      if (button && this.spec) this.action(button.dataset.action, Number(button.dataset.index));
    });
    this.openButton.addEventListener("click", () => this.open());
    this.saveToml.addEventListener("click", () => this.save("toml"));
    this.saveJson.addEventListener("click", () => this.save("json"));
    this.exampleButton.addEventListener("click", () => this.loadExample());
    this.linkButton.addEventListener("click", async () => {
      await copyText(location.href);
      this.fileStatus.textContent = "A link to this alignment is on the clipboard.";
    });
    this.exportButtons.addEventListener("click", (event) => {
      const button = event.target.closest("button[data-format]");
      if (button) this.export(button.dataset.format);
    });
    this.violations.addEventListener("click", (event) => {
      const row = event.target.closest(".violation-row");
      if (row) this.choose(row.dataset.key);
    });
    this.violations.addEventListener("keydown", (event) => {
      const row = event.target.closest(".violation-row");
      if (row && (event.key === "Enter" || event.key === " ")) {
        event.preventDefault();
        this.choose(row.dataset.key);
      }
    });
    for (const [el, kind] of [[this.planSvg, "plan"], [this.kappaSvg, "station"], [this.zSvg, "station"],
      [this.profileSvg, "station"]]) {
      el.addEventListener("pointermove", (event) => this.hover(event, el, kind));
      el.addEventListener("pointerleave", () => this.hover(null));
    }
    this.wirePlan();
    // Redrawn when the plan's width changes (observed on its figure: on a narrow screen .content has no box).
    let width = 0;
    new ResizeObserver(() => {
      const w = this.planBox.clientWidth;
      if (w && Math.abs(w - width) > 1) { width = w; if (this.result) requestAnimationFrame(() => this.draw()); }
    }).observe(this.planBox);
  }

  /** Zoom and pan of the plan: wheel (and pinch), drag, the zoom buttons, and keys on the focused plan. */
  wirePlan() {
    const el = this.planSvg;
    el.addEventListener("wheel", (event) => {
      if (!this.plan || !this.result) return;
      event.preventDefault();
      // Pixels (a pinch arrives as a wheel with ctrlKey, in small steps); lines and pages made pixels.
      const unit = event.deltaMode === 1 ? 16 : event.deltaMode === 2 ? window.innerHeight : 1;
      const factor = Math.pow(2, -event.deltaY * unit / (event.ctrlKey ? 100 : 300));
      this.zoomPlan(factor, this.planPoint(event));
    }, { passive: false });
    el.addEventListener("pointerdown", (event) => {
      if (event.button !== 0 || !this.plan || !this.result) return;
      this.drag = { id: event.pointerId, x: event.clientX, y: event.clientY, view: this.currentView(), moved: false };
      el.setPointerCapture(event.pointerId);
    });
    el.addEventListener("pointermove", (event) => {
      const d = this.drag;
      if (!d || event.pointerId !== d.id) return;
      const dx = event.clientX - d.x, dy = event.clientY - d.y;
      if (!d.moved && Math.hypot(dx, dy) < 3) return;  // a click, not yet a pan
      if (!d.moved) { d.moved = true; el.classList.add("panning"); this.hover(null); }
      // Client px to viewBox px (the plan keeps its aspect ratio, so one factor for both).
      const k = 1 / el.getScreenCTM().a;
      this.setPlanView({ cx: d.view.cx - dx * k * d.view.scale, cy: d.view.cy + dy * k * d.view.scale,
        scale: d.view.scale });
    });
    const end = (event) => {
      if (!this.drag || event.pointerId !== this.drag.id) return;
      this.drag = null;
      el.classList.remove("panning");
      if (el.hasPointerCapture(event.pointerId)) el.releasePointerCapture(event.pointerId);
    };
    el.addEventListener("pointerup", end);
    el.addEventListener("pointercancel", end);
    el.addEventListener("keydown", (event) => {
      if (!this.plan || !this.result || event.altKey || event.ctrlKey || event.metaKey) return;
      const view = this.currentView();
      const step = 0.1 * view.scale;  // m per px of the view, times 10 % of the view in px below
      const i = this.plan.inner;
      const pan = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] }[event.key];
      if (event.key === "+" || event.key === "=") this.zoomPlan(ZOOM_STEP);
      else if (event.key === "-" || event.key === "_") this.zoomPlan(1 / ZOOM_STEP);
      else if (event.key === "0" || event.key === "Home") this.fitPlan();
      else if (pan) {
        this.setPlanView({ cx: view.cx + pan[0] * step * (i.x1 - i.x0), cy: view.cy + pan[1] * step * (i.y1 - i.y0),
          scale: view.scale });
      } else return;
      event.preventDefault();
    });
    this.zoomControls.addEventListener("click", (event) => {
      const button = event.target.closest("button[data-zoom]");
      if (!button || !this.plan) return;
      const action = button.dataset.zoom;
      if (action === "fit") this.fitPlan();
      else this.zoomPlan(action === "in" ? ZOOM_STEP : 1 / ZOOM_STEP);
    });
  }

  /** The map point (m) under a pointer event in the current view (a frame ahead of the drawn plan while wheeling). */
  planPoint(event) {
    const p = this.planSvg.createSVGPoint();
    p.x = event.clientX;
    p.y = event.clientY;
    const q = p.matrixTransform(this.planSvg.getScreenCTM().inverse());
    const i = this.plan.inner, v = this.currentView();
    return [v.cx + (q.x - (i.x0 + i.x1) / 2) * v.scale, v.cy - (q.y - (i.y0 + i.y1) / 2) * v.scale];
  }

  /** The plan's view now: the user's, or the fitted one. */
  currentView() {
    return { ...(this.planView || this.planFit) };
  }

  /** Zoom the plan by `factor` (> 1 nearer) about the map point `at` (m; the centre of the view if not given). */
  zoomPlan(factor, at = null) {
    const view = this.currentView();
    const scale = this.clampScale(view.scale / factor);
    if (!at) { this.setPlanView({ ...view, scale }); return; }
    // The point under the pointer stays there: centre' = at + (centre − at) · scale' / scale.
    const t = scale / view.scale;
    this.setPlanView({ cx: at[0] + (view.cx - at[0]) * t, cy: at[1] + (view.cy - at[1]) * t, scale });
  }

  /** A scale (m per px) within the zoom limits: MIN_SCALE deep, ZOOM_OUT_LIMIT times the fitted view out. */
  clampScale(scale) {
    return Math.min(Math.max(scale, MIN_SCALE), ZOOM_OUT_LIMIT * this.planFit.scale);
  }

  /** Show the whole route again. */
  fitPlan() {
    this.planView = null;
    this.schedulePlan();
  }

  /** Set the user's view and draw the plan at the next frame. */
  setPlanView(view) {
    const i = this.plan.inner;
    this.planView = this.clampView(view, i.x1 - i.x0, i.y1 - i.y0);
    this.schedulePlan();
  }

  /** A view within the limits, on a frame of w × h px: the scale clamped, the centre inside the fitted view. */
  clampView(view, w, h) {
    const f = this.planFit;
    const hw = f.scale * w / 2, hh = f.scale * h / 2;
    return {
      cx: Math.min(Math.max(view.cx, f.cx - hw), f.cx + hw),
      cy: Math.min(Math.max(view.cy, f.cy - hh), f.cy + hh),
      scale: this.clampScale(view.scale),
    };
  }

  /** Draw the plan (and its highlight) once at the next animation frame, however many view changes come first. */
  schedulePlan() {
    if (this.planFrame) return;
    this.planFrame = requestAnimationFrame(() => {
      this.planFrame = 0;
      if (!this.result) return;
      this.drawPlan(this.result);
      this.drawHighlight();
    });
  }

  /** The spec changed: keep it in the URL and lay the route out again. */
  changed() {
    setHashValue("alignment", this.spec);
    this.wait();
    this.request();
  }

  /** A change that alters the form itself (a PI's type, a VPI's curve, ...): edit the spec, re-draw the form. */
  structural(el) {
    const kind = el.dataset.structural;
    const spec = this.spec;
    if (kind === "profile") {
      if (el.checked) {
        spec.profile = this.profileStash || this.defaultProfile();
      } else {
        this.profileStash = spec.profile;
        delete spec.profile;
      }
    } else if (kind === "pi-type") {
      const i = keys(el.dataset.field)[1];
      this.switchType(spec.pi[i], el.value);
    } else if (kind === "pi-solve") {
      const i = Number(el.dataset.index);
      const pi = spec.pi[i];
      if (el.value === "tangents") {
        const [t1, t2] = this.tangentLengths(i);
        delete pi.min_radius;
        pi.t1 = t1; pi.t2 = t2;
      } else {
        delete pi.t1; delete pi.t2;
        pi.min_radius = this.smallestRadius(i) ?? 1000;
      }
    } else if (kind === "pi-exit") {
      const pi = spec.pi[Number(el.dataset.index)];
      if (el.checked) delete pi.exit;
      else pi.exit = clone(isTable(pi.entry) ? pi.entry : { length: 100 });
    } else if (kind === "vpi-curve") {
      const vpi = getPath(spec, el.dataset.field.replace(/\.curve$/, ""));
      for (const k of ["smooth", "form", "before", "interior_knots"]) if (el.value !== "polynomial") delete vpi[k];
      if (!el.value) { delete vpi.curve; delete vpi.length; } else {
        vpi.curve = el.value;
        if (vpi.length === undefined) vpi.length = 200;
      }
    }
    this.renderForm();
    this.refocus(el);
    this.changed();
  }

  /** Focus the control that plays the part of `el` (same data-field, or same action and row) after a re-draw. */
  refocus(el) {
    const d = el.dataset;
    const target = d.field ? this.form.querySelector(`[data-field="${CSS.escape(d.field)}"]`)
      : d.index !== undefined ? this.form.querySelector(`[data-structural="${d.structural}"][data-index="${d.index}"]`)
        : el.id ? document.getElementById(el.id) : null;
    if (target) target.focus();
  }

  switchType(pi, type) {
    const stash = this.stashes.get(pi) || {};
    for (const k of Object.keys(pi)) {
      if (!["easting", "northing", "type"].includes(k)) { stash[k] = pi[k]; delete pi[k]; }
    }
    pi.type = type;
    const radius = stash.radius ?? stash.min_radius ?? 1000;
    if (type === "arc") pi.radius = radius;
    else if (type === "transition-arc-transition") {
      pi.radius = radius;
      pi.entry = stash.entry ?? { length: 100 };
      if (stash.exit !== undefined) pi.exit = stash.exit;
    } else {
      if (stash.t1 !== undefined && stash.t2 !== undefined) { pi.t1 = stash.t1; pi.t2 = stash.t2; }
      else pi.min_radius = stash.min_radius ?? radius;
      if (stash.form !== undefined) pi.form = stash.form;
    }
    this.stashes.set(pi, stash);
  }

  /** Distances (m, rounded) from PI i to its TS and ST in the last layout, for a switch to t1, t2. */
  tangentLengths(i) {
    const pi = this.spec.pi[i];
    const points = this.result ? this.result.key_points.filter((k) => k.pi === i) : [];
    const first = points[0], last = points[points.length - 1];
    if (!first || !last) return [300, 300];
    const d = (k) => Math.round(Math.hypot(k.easting - pi.easting, k.northing - pi.northing) * 1000) / 1000;
    return [d(first), d(last)];
  }

  /** The smallest |radius| (m) of PI i's elements in the last layout, rounded, or null. */
  smallestRadius(i) {
    const checks = this.result && this.result.checks;
    const radii = checks ? checks.elements.filter((e) => e.pi === i && typeof e.min_radius === "number")
      .map((e) => Math.abs(e.min_radius)) : [];
    return radii.length ? Math.round(Math.min(...radii)) : null;
  }

  defaultProfile() {
    const start = stationValue(this.spec.start_station ?? 0) || 0;
    const end = this.result ? Math.ceil(this.result.end_station / 10) * 10 : start + 1000;
    return { vpi: [{ station: start, elevation: 100 }, { station: end, elevation: 100 }] };
  }

  action(action, i) {
    const spec = this.spec;
    if (!Array.isArray(spec.pi)) spec.pi = [];
    const pis = spec.pi;
    let focus = null;
    if (action === "pi-up" && i > 0) {
      [pis[i - 1], pis[i]] = [pis[i], pis[i - 1]];
      focus = `[data-action="pi-up"][data-index="${i - 1}"]`;
      if (i - 1 === 0) focus = `[data-action="pi-down"][data-index="0"]`;
    } else if (action === "pi-down" && i < pis.length - 1) {
      [pis[i], pis[i + 1]] = [pis[i + 1], pis[i]];
      focus = `[data-action="pi-down"][data-index="${i + 1}"]`;
      if (i + 1 === pis.length - 1) focus = `[data-action="pi-up"][data-index="${i + 1}"]`;
    } else if (action === "pi-insert" || action === "add-pi") {
      const at = action === "add-pi" ? pis.length : i + 1;
      pis.splice(at, 0, this.newPi(at));
      focus = `[data-field="pi[${at}].easting"]`;
    } else if (action === "pi-remove") {
      pis.splice(i, 1);
      focus = pis.length ? `[data-action="pi-remove"][data-index="${Math.min(i, pis.length - 1)}"]`
        : `[data-action="add-pi"]`;
    } else if (action === "vpi-insert" || action === "add-vpi" || action === "vpi-remove") {
      const vpis = spec.profile.vpi;
      if (action === "vpi-remove") {
        vpis.splice(i, 1);
        focus = `[data-action="vpi-remove"][data-index="${Math.min(i, vpis.length - 1)}"]`;
      } else {
        const at = action === "add-vpi" ? vpis.length : i + 1;
        vpis.splice(at, 0, this.newVpi(vpis, at));
        focus = `[data-field="profile.vpi[${at}].station"]`;
      }
    } else {
      return;
    }
    this.renderForm();
    const target = this.form.querySelector(focus);
    if (target) target.focus();
    this.changed();
  }

  /** A PI to insert at index `at`: off the middle of its leg (by 8 % of the leg, to the left), an arc. */
  newPi(at) {
    const pis = this.spec.pi;
    const point = (t) => (isTable(t) ? [Number(t.easting), Number(t.northing)] : [NaN, NaN]);
    const a = at === 0 ? point(this.spec.start) : point(pis[at - 1]);
    const b = at === pis.length ? point(this.spec.end) : point(pis[at]);
    if (![...a, ...b].every(Number.isFinite)) return { easting: 0, northing: 0, type: "arc", radius: 1000 };
    const [de, dn] = [b[0] - a[0], b[1] - a[1]];
    return {
      easting: Math.round((a[0] + b[0]) / 2 - 0.08 * dn), northing: Math.round((a[1] + b[1]) / 2 + 0.08 * de),
      type: "arc", radius: 1000,
    };
  }

  newVpi(vpis, at) {
    const s = (v) => (isTable(v) ? stationValue(v.station) : NaN);
    const z = (v) => (isTable(v) ? Number(v.elevation) : NaN);
    if (at >= vpis.length) {
      const last = vpis[vpis.length - 1];
      return { station: Math.round((s(last) || 0) + 500), elevation: Number.isFinite(z(last)) ? z(last) : 100 };
    }
    const a = vpis[at - 1], b = vpis[at];
    const station = Math.round((s(a) + s(b)) / 2);
    const elevation = Math.round(((z(a) + z(b)) / 2) * 1000) / 1000;
    return { station: Number.isFinite(station) ? station : 0, elevation: Number.isFinite(elevation) ? elevation : 100 };
  }

  // ------------------------------------------------------------- loading
  async start() {
    const saved = hashValue("alignment");
    if (isTable(saved)) this.setSpec(saved, { push: false });
    else await this.loadExample();
  }

  setSpec(spec, { push = true } = {}) {
    this.spec = clone(spec);
    this.stashes = new WeakMap();
    this.profileStash = null;
    this.selected = null;
    this.planView = null;
    this.renderForm();
    if (push) setHashValue("alignment", this.spec);
    this.wait();
    this.request();
  }

  /** The view is waiting for a spec (a file, the example): "busy" until it is laid out. */
  wait() {
    this.requested += 1;
    this.section.dataset.state = this.result ? "busy" : "loading";
  }

  /** Nothing more is coming: the state of the last answer again. */
  settle() {
    this.requested += 1;
    this.section.dataset.state = this.error || !this.result ? "invalid" : "ready";
  }

  async loadExample() {
    this.wait();
    try {
      this.setSpec(await api("/api/examples/alignment"));
      this.fileStatus.classList.remove("warn");
      this.fileStatus.textContent = "The example road at 100 km/h (examples/road_100kmh.toml).";
    } catch (error) {
      this.settle();
      this.fail(error, this.fileStatus);
    }
  }

  async open() {
    const file = await openTextFile(".toml,.json,application/json,application/toml");
    if (!file) return;
    const syntax = /\.json$/i.test(file.name) ? "json" : "toml";
    this.wait();
    try {
      const answer = await api("/api/spec/parse", { text: file.text, syntax });
      if (answer.kind === "design") {
        this.settle();
        this.fileStatus.textContent = `${file.name} is a design spec (one transition curve), not an alignment: ` +
          "open it in the Transition tab.";
        this.fileStatus.classList.add("warn");
        return;
      }
      this.fileStatus.classList.remove("warn");
      this.setSpec(answer.spec);
      this.fileStatus.textContent = `Opened ${file.name}.`;
    } catch (error) {
      this.settle();
      this.fail(error, this.fileStatus, `${file.name}: `);
    }
  }

  async save(syntax) {
    try {
      const name = await download("/api/spec/text", { spec: this.spec, syntax, name: this.spec.name || "alignment" });
      this.fileStatus.classList.remove("warn");
      this.fileStatus.textContent = `Saved ${name}.`;
    } catch (error) {
      this.fail(error, this.fileStatus);
    }
  }

  async export(format) {
    const body = { spec: this.spec, format };
    if (format === "csv") {
      const text = this.intervalInput.value.trim();
      if (text !== "") body.options = { interval: NUMBER.test(text) ? Number(text) : text };
    }
    exportOutcome(this.exportStatus, format, `Writing ${format.toUpperCase()}…`);  // in view while the server writes
    try {
      const name = await download("/api/export/alignment", body);
      exportOutcome(this.exportStatus, format, `Saved ${name}.`);
    } catch (error) {
      if (!(error instanceof ApiError)) throw error;
      exportOutcome(this.exportStatus, format, error.message, error);
    }
  }

  /** Show an error of a side action (open, save, export) in its status line. */
  fail(error, where, prefix = "") {
    if (!(error instanceof ApiError)) throw error;
    where.classList.add("warn");
    where.textContent = prefix + error.message;
  }

  // ------------------------------------------------------------ computing
  async compute() {
    const asked = this.requested;
    const spec = clone(this.spec);
    try {
      const result = await api("/api/alignment", { spec, samples: 48 });
      this.error = null;
      this.result = result;
      this.series = routeSeries(result);
      if (this.selected && !result.checks.violations.some((v) => violationKey(v) === this.selected)) {
        this.selected = null;
      }
      this.draw();
    } catch (error) {
      if (!(error instanceof ApiError)) throw error;
      this.error = error;
    }
    this.showError();
    if (asked === this.requested) this.section.dataset.state = this.error ? "invalid" : "ready";
  }

  /** Show this.error next to the input it names, or at the top of the form; grey the drawing meanwhile. */
  showError() {
    for (const el of this.form.querySelectorAll(".invalid")) { el.classList.remove("invalid"); el.removeAttribute("aria-invalid"); }
    for (const el of this.form.querySelectorAll(".field-error")) el.textContent = "";
    for (const el of this.form.querySelectorAll(".row-invalid")) el.classList.remove("row-invalid");
    this.general.hidden = true;
    this.general.textContent = "";
    const error = this.error;
    const stale = Boolean(error) && Boolean(this.result);
    this.charts.classList.toggle("stale", stale);
    this.tables.classList.toggle("stale", stale);
    this.report.classList.toggle("stale", stale);
    this.staleNote.hidden = !stale;
    if (!error) return;
    const field = this.errorField(error);
    const input = field ? this.form.querySelector(`[data-field="${CSS.escape(field)}"]`) : null;
    const slot = field ? this.form.querySelector(`[data-error-for="${CSS.escape(field)}"]`) : null;
    if (input && slot && !input.disabled) {
      input.classList.add("invalid");
      input.setAttribute("aria-invalid", "true");
      slot.textContent = error.message;
    } else {
      this.general.textContent = error.message;
      this.general.hidden = false;
    }
    // Rows the message names (the layout's "pis[1]", the profile's "VPI 2") are outlined.
    for (const m of error.message.matchAll(/\bpis?\[(\d+)\]/g)) {
      const row = this.piTable.querySelector(`tbody[data-pi="${m[1]}"]`);
      if (row) row.classList.add("row-invalid");
    }
    for (const m of error.message.matchAll(/\b(?:VPI (\d+)|profile\.vpi\[(\d+)\])/g)) {
      const row = this.vpiTable.querySelector(`tbody[data-vpi="${m[1] ?? m[2]}"]`);
      if (row) row.classList.add("row-invalid");
    }
    if (!this.result) this.placeholder("No layout yet: the spec has an error (see the form).");
  }

  /** The spec path of an error: the server's field, made exact for a missing key ("pi[0]" → "pi[0].radius"). */
  errorField(error) {
    const missing = /missing key '(\w+)' in (\S+)/.exec(error.message);
    if (missing) return `${missing[2].replace(/[;,:]$/, "").replace(/^\[(.*)\]$/, "$1")}.${missing[1]}`;
    return error.field;
  }

  /** Before any valid layout: a note in place of the plan, no other charts, the checks not run. */
  placeholder(text) {
    this.planSvg.setAttribute("viewBox", "0 0 600 80");
    this.planSvg.replaceChildren(svg("text", { x: 300, y: 44, class: "axis-label", "text-anchor": "middle" }, null, text));
    this.planLegend.replaceChildren();
    this.zoomControls.hidden = true;
    delete this.planSvg.dataset.domain;
    for (const box of [this.kappaBox, this.zBox, this.profileBox]) box.hidden = true;
    this.report.querySelector(".route-name").textContent = isTable(this.spec) && this.spec.name ? this.spec.name : "route";
    this.status.textContent = "—";
    this.status.className = "badge";
    this.statusNote.textContent = "not checked";
    this.checkNumbers.replaceChildren();
    this.violations.replaceChildren();
    this.violations.hidden = true;
    this.tables.replaceChildren();
  }

  // -------------------------------------------------------------- drawing
  /** Draw the last valid layout: report, plan, station charts, tables, and the highlighted violation. */
  draw() {
    const r = this.result;
    if (!r) return;
    this.kappaBox.hidden = this.zBox.hidden = false;
    this.drawReport(r);
    this.drawPlan(r);
    this.drawStationCharts(r);
    this.drawTables(r);
    this.drawHighlight();
  }

  drawReport(r) {
    const c = r.checks;
    const k = c.criteria;
    this.report.querySelector(".route-name").textContent = r.name;
    this.status.textContent = c.passed ? "PASS" : "FAIL";
    this.status.className = `badge ${c.passed ? "pass" : "fail"}`;
    const count = c.violations.length;
    this.statusNote.textContent = c.passed ? "no violations" : `${count} violation${count === 1 ? "" : "s"}`;
    this.minRadiusNote.textContent = `R_min = v²/(g (e_max + f_max)) = ${fmt(k.min_radius, 3)} m at ` +
      `${fmtSig(k.speed_kmh, 6)} km/h (${fmt(k.speed, 3)} m/s).`;
    const item = (label, value, ok = null) => html("div", { class: "check-number" }, [
      html("span", { class: "k" }, [], label),
      html("span", { class: `v${ok === null ? "" : ok ? " ok" : " bad"}` }, [], value),
    ]);
    const minR = typeof c.min_radius === "number" ? Math.abs(c.min_radius) : Infinity;
    this.checkNumbers.replaceChildren(
      item("stations", `${fmtStation(r.start_station)} – ${fmtStation(r.end_station)}`),
      item("length", `${fmt(r.length, 3)} m, ${r.elements.length} elements`),
      item("smallest radius", `${fmt(minR, 3)} m (R_min ${fmt(k.min_radius, 3)} m)`, minR >= k.min_radius - 1e-9),
      item("max |z|", `${fmt(c.max_abs_z, 3)} m/s³ (limit ${fmtSig(k.comfort_limit)} m/s³)`,
        c.max_abs_z <= k.comfort_limit),
      item("max lateral acceleration", `${fmt(c.max_lateral_acceleration, 3)} m/s²`),
    );
    const rows = c.violations.map((v, i) => {
      const key = violationKey(v);
      const where = v.end_station > v.start_station
        ? `${fmtStation(v.start_station)} – ${fmtStation(v.end_station)}` : `at ${fmtStation(v.start_station)}`;
      const at = v.pi !== null && v.pi !== undefined ? `PI ${v.pi}` : v.joint !== null ? `joint ${v.joint}` : "";
      return html("div", {
        class: "violation-row", role: "button", tabindex: 0, "aria-pressed": String(key === this.selected),
        "data-key": key, "data-check": v.check, "data-start-station": v.start_station,
        "data-end-station": v.end_station, "data-index": i, title: "Show this stretch on the plan and the charts",
      }, [
        html("span", { class: "v-head" }, [
          html("span", { class: "v-check" }, [], `${i + 1}. ${CHECK_NAME[v.check] || v.check}`),
          html("span", { class: "v-where" }, [], `${at ? at + ", " : ""}${where}`),
          html("span", { class: "v-value" }, [], `${fmtSig(v.value, 5)} ${v.unit} (limit ${fmtSig(v.limit, 5)} ${v.unit})`),
        ]),
        html("span", { class: "v-message" }, [], v.message),
      ]);
    });
    this.violations.replaceChildren(...rows);
    this.violations.hidden = !rows.length;
  }

  /** A fresh Chart on an svg, as wide in the viewBox as on the screen (text at its CSS size). */
  chart(el, height, margin = MARGIN) {
    const width = Math.max(360, Math.round(el.getBoundingClientRect().width || this.lastWidth || 900));
    this.lastWidth = width;
    return new Chart(el, { width, height, margin });
  }

  drawPlan(r) {
    const elements = r.drawing.elements;
    const pis = r.drawing.pis;
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    const grow = ([e, n]) => { x0 = Math.min(x0, e); x1 = Math.max(x1, e); y0 = Math.min(y0, n); y1 = Math.max(y1, n); };
    for (const e of elements) e.points.forEach(grow);
    pis.forEach(grow);
    // One scale for both axes; room of `room` px round the drawing for the labels.
    const margin = PLAN_MARGIN;
    const width = Math.max(360, Math.round(this.planSvg.getBoundingClientRect().width || this.lastWidth || 900));
    const innerW = width - margin.left - margin.right;
    const room = 64;
    const spanX = Math.max(x1 - x0, 1), spanY = Math.max(y1 - y0, 1);
    const maxInner = Math.max(280, Math.min(620, Math.round(window.innerHeight * 0.62)));
    let scale = spanX / (innerW - 2 * room);  // m per px
    let innerH = spanY / scale + 2 * room;
    if (innerH > maxInner) { innerH = maxInner; scale = spanY / (innerH - 2 * room); }
    innerH = Math.max(innerH, 220);
    const chart = this.chart(this.planSvg, Math.round(innerH + margin.top + margin.bottom), margin);
    chart.setDomain(x0 - room * scale, x1 + room * scale, y0 - room * scale, y1 + room * scale, true);
    const inner = chart.inner;
    const frameW = inner.x1 - inner.x0, frameH = inner.y1 - inner.y0;
    const fit = chart.domain;
    this.planFit = { cx: (fit[0] + fit[1]) / 2, cy: (fit[2] + fit[3]) / 2, scale: (fit[1] - fit[0]) / frameW };
    if (this.planView) {
      // The user's view, kept across edits: its centre and scale, on this drawing's frame (limits re-applied).
      const v = this.planView = this.clampView(this.planView, frameW, frameH);
      const hw = v.scale * frameW / 2, hh = v.scale * frameH / 2;
      chart.setDomain(v.cx - hw, v.cx + hw, v.cy - hh, v.cy + hh);
    }
    scale = (chart.domain[1] - chart.domain[0]) / frameW;  // m per px, the same in x and y
    const xticks = Math.max(3, Math.floor(innerW / 110)), yticks = Math.max(3, Math.floor(innerH / 60));
    const decimals = Math.max(tickDecimals(niceTicks(chart.domain[0], chart.domain[1], xticks)),
      tickDecimals(niceTicks(chart.domain[2], chart.domain[3], yticks)));
    const coord = (v) => fmt(v, decimals);
    chart.reset({ xlabel: "easting (m)", ylabel: "northing (m)", xfmt: coord, yfmt: coord, xticks, yticks });
    this.plan = chart;
    this.planSvg.dataset.domain = chart.domain.join(" ");
    this.zoomControls.hidden = false;
    const px = ([e, n]) => [chart.x(e), chart.y(n)];
    const placer = new LabelPlacer(inner);
    // The zoom buttons cover the top right corner of the frame: nothing is placed under them.
    placer.addBox({ x0: inner.x1 - ZOOM_BOX.width, x1: inner.x1, y0: inner.y0, y1: inner.y0 + ZOOM_BOX.height });
    const visible = ([u, v]) => u >= inner.x0 && u <= inner.x1 && v >= inner.y0 && v <= inner.y1;

    chart.line(pis, { class: "polygon tangent-polygon", "data-role": "tangent-polygon" });
    this.planHighlights = svg("g", { class: "highlights" }, chart.plot);
    const layer = svg("g", { class: "elements" }, chart.plot);
    const kinds = new Set();
    for (const e of elements) {
      const s = r.elements[e.index];
      kinds.add(e.kind);
      const path = chart.line(e.points, {
        class: `element ${KIND_CLASS[e.kind] || "el-general"}`, "data-kind": e.kind, "data-index": e.index,
        "data-pi": e.pi ?? "", "data-start-station": s.start_station, "data-end-station": s.end_station,
      }, layer);
      svg("title", {}, path, `element ${e.index}: ${KIND_NAME[e.kind] || e.kind}${e.pi !== null ? `, PI ${e.pi}` : ""}\n` +
        `${fmtStation(s.start_station)} – ${fmtStation(s.end_station)}, L = ${fmt(s.length, 3)} m, ` +
        `R = ${fmt(s.radius, 3)} m`);
      placer.addPolyline(e.points.map(px));
    }

    // PIs: open triangles, "PI i" beside them, outside the curve.
    const marks = svg("g", { class: "pi-marks" }, chart.plot);
    pis.slice(1, -1).forEach((p, i) => {
      const [u, v] = px(p);
      const tri = svg("path", { d: `M${u},${v - 6}L${u + 5.5},${v + 4}L${u - 5.5},${v + 4}Z`, class: "pi-mark",
        "data-pi": i }, marks);
      svg("title", {}, tri, `PI ${i}: E ${fmt(p[0], 3)} m, N ${fmt(p[1], 3)} m`);
      placer.addBox({ x0: u - 6, x1: u + 6, y0: v - 7, y1: v + 5 });
    });

    // The scale bar: in the corner where it hides the least of the drawing.
    const metres = niceLength(110 * scale);
    const lw = metres / scale + 92, lh = 26;
    const corners = [
      { x0: inner.x0 + 8, y0: inner.y0 + 8 }, { x0: inner.x1 - 8 - lw, y0: inner.y0 + 8 },
      { x0: inner.x0 + 8, y0: inner.y1 - 8 - lh }, { x0: inner.x1 - 8 - lw, y0: inner.y1 - 8 - lh },
    ].map((c) => ({ ...c, x1: c.x0 + lw, y1: c.y0 + lh }));
    const scaleBox = corners.map((c) => [placer.cost(c), c]).sort((a, b) => a[0] - b[0])[0][1];
    placer.addBox(scaleBox);

    // Key points: a dot each, and a label "TS / 1+882.80" across the alignment where there is room.
    const keyLayer = svg("g", { class: "key-points" }, chart.plot);
    const labelLayer = svg("g", { class: "key-labels" }, chart.plot);
    const piPx = pis.slice(1, -1).map(px);
    const groups = [];
    for (const k of r.key_points) {
      const last = groups[groups.length - 1];
      if (last && Math.abs(last.station - k.station) < 1e-6) last.labels.push(k.label);
      else groups.push({ ...k, labels: [k.label] });
      const [u, v] = px([k.easting, k.northing]);
      const dot = svg("circle", { cx: u, cy: v, r: 3.4, class: "key-point", "data-label": k.label,
        "data-station": k.station, "data-pi": k.pi ?? "" }, keyLayer);
      svg("title", {}, dot, `${k.label} ${fmtStation(k.station)}\nE ${fmt(k.easting, 3)} m, N ${fmt(k.northing, 3)} m`);
      placer.addBox({ x0: u - 3, x1: u + 3, y0: v - 3, y1: v + 3 });
    }
    // PI labels first (short, close to their triangles), then the key points in station order.
    pis.slice(1, -1).forEach((p, i) => {
      const [u, v] = px(p);
      if (!visible([u, v])) return;
      const text = `PI ${i}`;
      const w = textWidth(text, 11), h = 14;
      const near = this.nearestRoutePoint(u, v);
      let [du, dv] = near ? [u - near[0], v - near[1]] : [0, -1];
      const len = Math.hypot(du, dv) || 1;
      [du, dv] = [du / len, dv / len];
      const candidates = [];
      for (const dist of [10, 16, 24]) {
        for (const turn of [0, 0.6, -0.6, 1.2, -1.2, Math.PI / 2, -Math.PI / 2, Math.PI]) {
          const cu = du * Math.cos(turn) - dv * Math.sin(turn), cv = du * Math.sin(turn) + dv * Math.cos(turn);
          const cx = u + cu * (dist + w / 2 * Math.abs(cu)), cy = v + cv * (dist + h / 2 * Math.abs(cv));
          candidates.push({ x0: cx - w / 2, x1: cx + w / 2, y0: cy - h / 2, y1: cy + h / 2 });
        }
      }
      const box = placer.place(candidates);
      if (box) {
        svg("text", { x: (box.x0 + box.x1) / 2, y: box.y1 - 3.5, class: "pi-label", "text-anchor": "middle" },
          labelLayer, text);
      }
    });
    // Each label goes across the alignment on the outside of its curve (towards its PI); labels close
    // along the route are first spread apart in station order, so that their leaders do not cross.
    const labels = groups.map((g) => {
      const [u, v] = px([g.easting, g.northing]);
      const [tu, tv] = this.tangentPx(g.station);
      const [nu, nv] = [-tv, tu];
      const target = g.pi !== null && g.pi !== undefined && piPx[g.pi] ? piPx[g.pi] : [u, v - 1];
      const side = (target[0] - u) * nu + (target[1] - v) * nv >= 0 ? 1 : -1;
      const name = g.labels.join("/"), station = fmtStation(g.station, 2);
      const w = Math.max(textWidth(name, 11), textWidth(station, 10.5)), h = 27;
      return { g, u, v, tu, tv, nu, nv, side, name, station, w, h, along: g.station / scale, shift: 0 };
    });
    for (const sgn of [1, -1]) {
      const group = labels.filter((l) => l.side === sgn);
      if (!group.length) continue;
      const gap = Math.max(...group.map((l) => l.w * Math.abs(l.tu) + l.h * Math.abs(l.tv))) + 6;
      spread(group.map((l) => l.along), gap).forEach((a, k) => { group[k].shift = a - group[k].along; });
    }
    for (const l of labels) {
      const { u, v, tu, tv, nu, nv, side, w, h } = l;
      if (!visible([u, v])) continue;
      const box = (sgn, lead, shift) => {
        const [mu, mv] = [sgn * nu, sgn * nv];
        const reach = lead + (w / 2) * Math.abs(mu) + (h / 2) * Math.abs(mv);
        const cx = u + mu * reach + tu * shift, cy = v + mv * reach + tv * shift;
        return { x0: cx - w / 2, x1: cx + w / 2, y0: cy - h / 2, y1: cy + h / 2 };
      };
      const candidates = [12, 28, 46].map((lead) => box(side, lead, l.shift));
      for (const sgn of [side, -side]) {
        for (const lead of [12, 26, 42, 60, 82]) {
          for (const shift of [0, -14, 14, -28, 28, -44, 44]) candidates.push(box(sgn, lead, shift));
        }
      }
      const placed = placer.place(candidates);
      if (!placed) continue;
      const qx = Math.min(Math.max(u, placed.x0), placed.x1), qy = Math.min(Math.max(v, placed.y0), placed.y1);
      svg("line", { x1: u, y1: v, x2: qx, y2: qy, class: "leader" }, labelLayer);
      const cx = (placed.x0 + placed.x1) / 2;
      const text = svg("text", { x: cx, y: placed.y0 + 11, class: "kp-label", "text-anchor": "middle",
        "data-label": l.name, "data-station": l.g.station }, labelLayer);
      svg("tspan", { class: "kp-name" }, text, l.name);
      svg("tspan", { x: cx, dy: 12.5 }, text, l.station);
    }

    this.drawScale(chart, scaleBox, metres, scale);
    this.drawLegend(kinds, r.checks.violations.length > 0);
    this.planCursor = svg("g", { class: "cursor" }, chart.overlay);
  }

  /** A scale bar and the north arrow (the plan is true to scale, north up). */
  drawScale(chart, box, metres, scale) {
    const g = svg("g", { class: "scale", transform: `translate(${box.x0},${box.y0})` }, chart.plot);
    svg("rect", { class: "bg", x: 0, y: 0, width: box.x1 - box.x0, height: box.y1 - box.y0, rx: 3 }, g);
    const len = metres / scale;
    svg("path", { d: `M10,9v7h${len}v-7`, class: "scale-bar" }, g);
    svg("text", { x: 16 + len, y: 17 }, g, `${fmtSig(metres)} m`);
    svg("text", { x: box.x1 - box.x0 - 14, y: 17, class: "north", "text-anchor": "middle" }, g, "N↑");
  }

  /** The legend of the plan, below it: the element types drawn, the tangent polygon, key points, violations. */
  drawLegend(kinds, violations) {
    const swatch = (draw) => {
      const el = svg("svg", { class: "swatch", width: 30, height: 12, viewBox: "0 0 30 12", "aria-hidden": "true" });
      draw(el);
      return el;
    };
    const items = Object.keys(KIND_CLASS).filter((k) => kinds.has(k)).map((k) => [swatch((el) => svg("line",
      { x1: 1, x2: 29, y1: 6, y2: 6, class: `element ${KIND_CLASS[k]}` }, el)), KIND_NAME[k]]);
    items.push([swatch((el) => {
      svg("line", { x1: 1, x2: 29, y1: 7, y2: 7, class: "polygon tangent-polygon" }, el);
      svg("path", { d: "M15,2L19.5,10L10.5,10Z", class: "pi-mark" }, el);
    }), "tangent polygon and PIs"]);
    items.push([swatch((el) => svg("circle", { cx: 15, cy: 6, r: 3.4, class: "key-point" }, el)),
      "key point and its station"]);
    if (violations) {
      items.push([swatch((el) => svg("line", { x1: 1, x2: 29, y1: 6, y2: 6, class: "highlight legend-violation" }, el)),
        "violation chosen in the report"]);
    }
    this.planLegend.replaceChildren(...items.map(([mark, text]) => html("span", { class: "legend-item" }, [mark, text])));
  }

  /** The nearest drawn route point to (u, v) px, or null. */
  nearestRoutePoint(u, v) {
    const s = this.series;
    if (!s || !this.plan) return null;
    let best = null, d = Infinity;
    for (let i = 0; i < s.s.length; i++) {
      const x = this.plan.x(s.e[i]), y = this.plan.y(s.n[i]);
      const dd = (x - u) ** 2 + (y - v) ** 2;
      if (dd < d) { d = dd; best = [x, y, i]; }
    }
    return best;
  }

  /** The unit tangent of the route at station s, in plan px (y down). */
  tangentPx(s) {
    const a = interpolate(this.series, s - 1, ["e", "n"]), b = interpolate(this.series, s + 1, ["e", "n"]);
    const du = this.plan.x(b.e) - this.plan.x(a.e), dv = this.plan.y(b.n) - this.plan.y(a.n);
    const len = Math.hypot(du, dv) || 1;
    return [du / len, dv / len];
  }

  drawStationCharts(r) {
    const c = r.checks;
    const k = c.criteria;
    const series = this.series;
    const x0 = r.start_station, x1 = r.end_station;
    const stationTicks = (chart) => Math.max(3, Math.floor((chart.inner.x1 - chart.inner.x0) / 95));
    const sfmt = (v) => fmtStation(v, 0);
    this.stationCharts = [];

    // Curvature, 1/km.
    const kappa = this.chart(this.kappaSvg, 250);
    const limitK = 1000 / k.min_radius;
    const peakK = Math.max(limitK, ...series.k.map((v) => Math.abs(v) * 1000)) * 1.2;
    kappa.setDomain(x0, x1, -peakK, peakK);
    kappa.reset({ xlabel: "station", ylabel: "κ (1/km, + left)", xfmt: sfmt, xticks: stationTicks(kappa) });
    this.keyLines(kappa, r, true);
    const fills = svg("g", { class: "kappa-fills" }, kappa.plot);
    for (const e of r.drawing.elements) {
      const pts = e.stations.map((s, i) => [s, 1000 * e.curvature[i]]);
      const d = pts.map(([u, v], i) => `${i ? "L" : "M"}${kappa.x(u).toFixed(2)},${kappa.y(v).toFixed(2)}`).join("") +
        `L${kappa.x(pts[pts.length - 1][0]).toFixed(2)},${kappa.y(0)}L${kappa.x(pts[0][0]).toFixed(2)},${kappa.y(0)}Z`;
      svg("path", { d, class: `kfill ${KIND_CLASS[e.kind]}` }, fills);
    }
    kappa.line(series.s.map((s, i) => [s, 1000 * series.k[i]]), { class: "kappa-line" });
    for (const e of r.drawing.elements) {
      kappa.line(e.stations.map((s, i) => [s, 1000 * e.curvature[i]]), {
        class: `kappa element-line ${KIND_CLASS[e.kind]}`, "data-index": e.index, "data-kind": e.kind });
    }
    for (const sign of [1, -1]) kappa.hline(sign * limitK, { class: "limit-line", "data-role": "curvature-limit" });
    kappa.label(x1, limitK, `±1/R_min = ±${fmt(limitK, 3)} 1/km (R_min = ${fmt(k.min_radius, 1)} m)`,
      { dx: -6, dy: -5, anchor: "end", cls: "label small limit-label" }, kappa.plot);
    this.stationCharts.push(kappa);

    // z, m/s³.
    const z = this.chart(this.zSvg, 230);
    const top = Math.max(k.comfort_limit, c.max_abs_z) * 1.25;
    z.setDomain(x0, x1, -top, top);
    z.reset({ xlabel: "station", ylabel: "z (m/s³)", xfmt: sfmt, xticks: stationTicks(z) });
    this.keyLines(z, r, false);
    const band = (a, b) => svg("rect", { x: z.inner.x0, width: z.inner.x1 - z.inner.x0, y: z.y(b), height: z.y(a) - z.y(b),
      class: "limit-band" }, z.plot);
    band(k.comfort_limit, top);
    band(-top, -k.comfort_limit);
    for (const sign of [1, -1]) z.hline(sign * k.comfort_limit, { class: "limit-line", "data-role": "comfort-limit" });
    z.line(series.s.map((s, i) => [s, series.z[i]]), { class: "kappa-line" });  // the jumps of z at the joints
    for (const e of r.drawing.elements) {
      z.line(e.stations.map((s, i) => [s, e.z[i]]), {
        class: `z-element ${KIND_CLASS[e.kind]}`, "data-index": e.index, "data-kind": e.kind });
    }
    // Joints where κ jumps: z is unbounded there.
    for (const j of c.joints) {
      if (!["G0", "G1", "none"].includes(j.achieved)) continue;
      z.vline(j.station, { class: "jump-line" });
      z.dot(j.station, 0, 4, { class: "mark-z" }, `${j.label} ${fmtStation(j.station)}: κ jumps, z is unbounded`);
    }
    const worst = c.elements.reduce((a, e) => (Math.abs(e.max_z) > Math.abs(a ? a.max_z : 0) ? e : a), null);
    if (worst && worst.max_z !== 0) {
      z.dot(worst.max_z_station, worst.max_z, 4, { class: "mark-z", "data-role": "max-z" },
        `max |z| = ${fmt(Math.abs(worst.max_z), 4)} m/s³ at ${fmtStation(worst.max_z_station)}`);
      const right = z.x(worst.max_z_station) > (z.inner.x0 + z.inner.x1) / 2;
      z.label(worst.max_z_station, worst.max_z, `max |z| = ${fmt(Math.abs(worst.max_z), 3)} m/s³`,
        { dx: right ? -8 : 8, dy: worst.max_z > 0 ? -6 : 14, anchor: right ? "end" : "start", cls: "label small" });
    }
    z.label(x1, k.comfort_limit, `comfort limit ±${fmtSig(k.comfort_limit)} m/s³`,
      { dx: -6, dy: -5, anchor: "end", cls: "label small limit-label" }, z.plot);
    this.stationCharts.push(z);

    // Vertical profile.
    const p = r.profile;
    this.profileBox.hidden = !p;
    this.profileChart = null;
    if (p) this.stationCharts.push(this.drawProfile(r, x0, x1, sfmt, stationTicks));
    this.stationCursors = this.stationCharts.map((chart) => svg("g", { class: "cursor" }, chart.overlay));
    this.stationHighlights = this.stationCharts.map((chart) => {
      const g = svg("g", { class: "highlights" }, chart.plot);
      chart.plot.insertBefore(g, chart.plot.firstChild);
      return g;
    });
  }

  drawProfile(r, x0, x1, sfmt, stationTicks) {
    const p = r.profile;
    const samples = r.drawing.profile;
    const chart = this.chart(this.profileSvg, 250);
    const inside = (s) => s >= x0 - 1e-9 && s <= x1 + 1e-9;
    const elevations = samples.elevations.filter((_, i) => inside(samples.stations[i]));
    const vpiElev = p.vpis.map((v) => v.elevation);
    let lo = Math.min(...elevations, ...vpiElev), hi = Math.max(...elevations, ...vpiElev);
    const pad = 0.22 * Math.max(hi - lo, 1);
    chart.setDomain(x0, x1, lo - pad, hi + pad);
    chart.reset({ xlabel: "station", ylabel: "elevation (m)", xfmt: sfmt, xticks: stationTicks(chart) });
    this.keyLines(chart, r, false);
    chart.line(p.vpis.map((v) => [v.station, v.elevation]), { class: "polygon grade-polygon" });
    const series = { s: samples.stations, z: samples.elevations };
    for (const c of p.curves) {
      const a = Math.max(c.bvc, x0), b = Math.min(c.evc, x1);
      if (b <= a) continue;
      const pts = [[a, interpolate(series, a, ["z"]).z]];
      samples.stations.forEach((s, i) => { if (s > a && s < b) pts.push([s, samples.elevations[i]]); });
      pts.push([b, interpolate(series, b, ["z"]).z]);
      chart.line(pts, { class: `vcurve ${c.kind === "parabola" ? "el-arc" : "el-transition"}`, "data-vpi": c.vpi });
    }
    chart.line(samples.stations.map((s, i) => [s, samples.elevations[i]]), { class: "profile-line" });
    // Grades at the middle of each grade line, VPIs and their curves.
    p.grades_percent.forEach((g, j) => {
      const a = Math.max(p.vpis[j].station, x0), b = Math.min(p.vpis[j + 1].station, x1);
      if (b - a < 1e-9) return;
      const m = (a + b) / 2;
      const t = (m - p.vpis[j].station) / (p.vpis[j + 1].station - p.vpis[j].station);
      const e = p.vpis[j].elevation + t * (p.vpis[j + 1].elevation - p.vpis[j].elevation);
      // Above the line, on the side where it falls away (the vertical scale is exaggerated).
      chart.label(m, e, `${g >= 0 ? "+" : "−"}${fmt(Math.abs(g), 3)} %`,
        { dx: g >= 0 ? -4 : 4, dy: -6, anchor: g >= 0 ? "end" : "start", cls: "label small grade-label" }, chart.plot);
    });
    p.vpis.forEach((v, i) => {
      if (!inside(v.station)) return;
      const u = chart.x(v.station), w = chart.y(v.elevation);
      const tri = svg("path", { d: `M${u},${w - 6}L${u + 5.5},${w + 4}L${u - 5.5},${w + 4}Z`, class: "pi-mark vpi-mark",
        "data-vpi": i }, chart.plot);
      svg("title", {}, tri, `VPI ${i}: ${fmtStation(v.station)}, elevation ${fmt(v.elevation, 3)} m`);
    });
    for (const c of p.curves) {
      if (!inside(c.station)) continue;
      const v = p.vpis[c.vpi];
      const crest = c.grade_out_percent < c.grade_in_percent;
      const kind = c.kind === "parabola" ? "parabola" : `polynomial n = ${c.degree}`;
      chart.label(c.station, v.elevation, `VPI ${c.vpi}: ${kind}, L = ${fmtSig(c.length)} m, K = ${fmt(c.k, 1)} m/%`,
        { dx: 0, dy: crest ? -10 : 18, anchor: "middle", cls: "label small" }, chart.plot);
    }
    for (const kp of p.key_points) {
      if (!inside(kp.station) || kp.name === "VPI" || kp.name === "START" || kp.name === "END") continue;
      chart.dot(kp.station, kp.elevation, kp.name === "HIGH" || kp.name === "LOW" ? 3.4 : 2.8,
        { class: `vkey vkey-${kp.name.toLowerCase()}`, "data-label": kp.name, "data-station": kp.station },
        `${kp.name} ${fmtStation(kp.station)}: elevation ${fmt(kp.elevation, 3)} m`, chart.plot);
    }
    this.profileChart = chart;
    return chart;
  }

  /** Dotted lines at the key points' stations; with labels, their names above the chart, spread apart. */
  keyLines(chart, r, labels) {
    const g = svg("g", { class: "key-lines" }, chart.plot);
    for (const k of r.key_points) svg("line", { x1: chart.x(k.station), x2: chart.x(k.station), y1: chart.inner.y0,
      y2: chart.inner.y1, class: "key-line" }, g);
    if (!labels) return;
    const at = r.key_points.map((k) => chart.x(k.station));
    const moved = spread(at, 24);
    const top = svg("g", { class: "key-names" }, chart.overlay);
    r.key_points.forEach((k, i) => {
      const u = Math.min(Math.max(moved[i], chart.inner.x0 + 8), chart.inner.x1 - 8);
      if (Math.abs(u - at[i]) > 1) {
        svg("line", { x1: at[i], x2: u, y1: chart.inner.y0, y2: chart.inner.y0 - 8, class: "leader" }, top);
      }
      svg("text", { x: u, y: chart.inner.y0 - 10, class: "tick key-name", "text-anchor": "middle",
        "data-label": k.label, "data-station": k.station }, top, k.label);
    });
  }

  drawTables(r) {
    const c = r.checks;
    const words = new Set(["type", "curve", "stretch", "label"]);  // text columns, left-aligned
    const table = (title, head, rows, cls = "") => html("section", { class: `card ${cls}` }, [
      html("h2", {}, [], title),
      html("div", { class: "table-scroll" }, [html("table", {}, [
        html("thead", {}, [html("tr", {}, head.map((h) => html("th", { scope: "col", class: words.has(h) ? "text" : null },
          [], h)))]),
        html("tbody", {}, rows.map((cells) => html("tr", {},
          cells.map((v, i) => html("td", { class: words.has(head[i]) ? "text" : null }, [], v))))),
      ])]),
    ]);
    const byIndex = new Map(c.elements.map((e) => [e.index, e]));
    const elements = table("Elements",
      ["#", "type", "PI", "start", "end", "length (m)", "radius (m)", "max |z| (m/s³)"],
      r.elements.map((e) => {
        const checked = byIndex.get(e.index);
        return [String(e.index), KIND_NAME[r.drawing.elements[e.index].kind] || e.kind, e.pi === null ? "–" : String(e.pi),
          fmtStation(e.start_station), fmtStation(e.end_station), fmt(e.length, 3), fmt(e.radius, 3),
          checked ? fmt(Math.abs(checked.max_z), 4) : "–"];
      }), "wide");
    const points = table("Key points", ["label", "station", "easting (m)", "northing (m)", "PI"],
      r.key_points.map((k) => [k.label, fmtStation(k.station), fmt(k.easting, 3), fmt(k.northing, 3),
        k.pi === null ? "–" : String(k.pi)]));
    const cards = [elements, points];
    const stretches = c.elements.flatMap((e) => e.stretches.map((s) => [e, s]));
    if (stretches.length) {
      cards.push(table("Transition lengths (Shortt: L ≥ v³ / (R z_limit))",
        ["stretch", "PI", "start", "end", "L (m)", "R (m)", "L min (m)"],
        stretches.map(([e, s]) => [s.label, String(e.pi), fmtStation(s.start_station), fmtStation(s.end_station),
          fmt(s.length, 3), fmt(s.radius, 1), fmt(s.required_length, 3)])));
    }
    if (r.profile && r.profile.curves.length) {
      cards.push(table("Vertical curves", ["VPI", "curve", "BVC", "EVC", "L (m)", "A (%)", "K (m/%)"],
        r.profile.curves.map((v) => [String(v.vpi), v.kind === "parabola" ? "parabola" : `polynomial n = ${v.degree}`,
          fmtStation(v.bvc), fmtStation(v.evc), fmt(v.length, 3),
          fmt(v.grade_out_percent - v.grade_in_percent, 3), fmt(v.k, 1)])));
    }
    this.tables.replaceChildren(...cards);
  }

  // ------------------------------------------------------------ highlight
  /** Highlight the violation with this key (or clear it if it is highlighted) and bring the plan into view. */
  choose(key) {
    this.selected = this.selected === key ? null : key;
    for (const row of this.violations.querySelectorAll(".violation-row")) {
      row.setAttribute("aria-pressed", String(row.dataset.key === this.selected));
    }
    if (this.selected) this.zoomToViolation();
    this.drawHighlight();
    if (this.selected) {
      const smooth = !window.matchMedia("(prefers-reduced-motion: reduce)").matches;
      this.planBox.scrollIntoView({ block: "nearest", behavior: smooth ? "smooth" : "auto" });
    }
  }

  /** Zoom the plan to the chosen violation's stretch, with a margin, unless the whole route shows it better. */
  zoomToViolation() {
    const v = this.result.checks.violations.find((x) => violationKey(x) === this.selected);
    if (!v || !this.plan) return;
    const points = stretchPoints(this.series, v.start_station, Math.max(v.end_station, v.start_station));
    const es = points.map((q) => q[0]), ns = points.map((q) => q[1]);
    const e0 = Math.min(...es), e1 = Math.max(...es), n0 = Math.min(...ns), n1 = Math.max(...ns);
    const i = this.plan.inner, pad = 70;  // px round the stretch
    const w = i.x1 - i.x0, h = i.y1 - i.y0;
    const scale = Math.max((e1 - e0) / (w - 2 * pad), (n1 - n0) / (h - 2 * pad), VIOLATION_SCALE);
    this.planView = scale >= this.planFit.scale ? null
      : this.clampView({ cx: (e0 + e1) / 2, cy: (n0 + n1) / 2, scale }, w, h);
    this.drawPlan(this.result);
  }

  drawHighlight() {
    if (!this.planHighlights) return;
    this.planHighlights.replaceChildren();
    for (const g of this.stationHighlights || []) g.replaceChildren();
    const v = this.selected && this.result.checks.violations.find((x) => violationKey(x) === this.selected);
    if (!v) return;
    const a = v.start_station, b = v.end_station;
    const data = { "data-start-station": a, "data-end-station": b, "data-check": v.check };
    const points = b > a ? stretchPoints(this.series, a, b) : [[interpolate(this.series, a, ["e", "n"]).e,
      interpolate(this.series, a, ["e", "n"]).n]];
    if (b > a) {
      this.plan.line(points, { class: "highlight", ...data }, this.planHighlights);
    } else {
      svg("circle", { cx: this.plan.x(points[0][0]), cy: this.plan.y(points[0][1]), r: 9, class: "highlight point",
        ...data }, this.planHighlights);
    }
    // A ring round it, so that a short stretch is found at a glance on a long route.
    const xs = points.map((q) => this.plan.x(q[0])), ys = points.map((q) => this.plan.y(q[1]));
    const cx = (Math.min(...xs) + Math.max(...xs)) / 2, cy = (Math.min(...ys) + Math.max(...ys)) / 2;
    const radius = Math.max(22, Math.hypot(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys)) / 2 + 12);
    // (Not when the stretch fills much of the plan, as on the zoom that choosing it brings.)
    const i = this.plan.inner;
    if (radius <= 0.4 * (i.y1 - i.y0)) svg("circle", { cx, cy, r: radius, class: "highlight-ring" }, this.planHighlights);
    this.stationCharts.forEach((chart, i) => {
      const u0 = chart.x(a), u1 = chart.x(b);
      svg("rect", { x: Math.min(u0, u1) - (b > a ? 0 : 1.5), width: Math.max(Math.abs(u1 - u0), 3),
        y: chart.inner.y0, height: chart.inner.y1 - chart.inner.y0, class: "highlight-band", ...data },
      this.stationHighlights[i]);
    });
  }

  // ---------------------------------------------------------------- hover
  /** A cursor at one station on every chart, with the values there in the tooltip. */
  hover(event, el = null, kind = null) {
    if (!this.result || !this.series || (this.drag && this.drag.moved)) return;
    for (const g of [this.planCursor, ...(this.stationCursors || [])]) if (g) g.replaceChildren();
    if (!event) { if (this.tooltip) this.tooltip.hidden = true; return; }
    let s;
    if (kind === "plan") {
      const [e, n] = this.plan.invert(event);
      const near = this.nearestRoutePoint(this.plan.x(e), this.plan.y(n));
      if (!near || Math.hypot(near[0] - this.plan.x(e), near[1] - this.plan.y(n)) > 30) {
        if (this.tooltip) this.tooltip.hidden = true;
        return;
      }
      s = this.series.s[near[2]];
    } else {
      const chart = this.stationCharts.find((c) => c.el === el);
      if (!chart) return;
      s = chart.invert(event)[0];
    }
    const r = this.result;
    if (!(s >= r.start_station && s <= r.end_station)) { if (this.tooltip) this.tooltip.hidden = true; return; }
    const at = interpolate(this.series, s, ["e", "n", "k", "z"]);
    this.plan.dot(at.e, at.n, 5, { class: "cursor-dot" }, null, this.planCursor);
    this.stationCharts.forEach((chart, i) => {
      svg("line", { x1: chart.x(s), x2: chart.x(s), y1: chart.inner.y0, y2: chart.inner.y1, class: "cursor-line" },
        this.stationCursors[i]);
    });
    const element = r.drawing.elements[at.element];
    const lines = [
      `station ${fmtStation(s, 2)}  (${element ? KIND_NAME[element.kind] : ""}, element ${at.element})`,
      `E ${fmt(at.e, 2)} m, N ${fmt(at.n, 2)} m`,
      `κ = ${fmt(1000 * at.k, 4)} 1/km, R = ${Math.abs(at.k) < 1e-12 ? "∞" : fmt(1 / at.k, 1)} m`,
      `z = ${fmt(at.z, 4)} m/s³`,
    ];
    if (r.drawing.profile) {
      const p = r.drawing.profile;
      const zz = interpolate({ s: p.stations, v: p.elevations }, s, ["v"]).v;
      lines.push(`elevation ≈ ${fmt(zz, 2)} m`);
    }
    if (this.tooltip) {
      this.tooltip.textContent = lines.join("\n");
      this.tooltip.hidden = false;
      const x = Math.min(event.clientX + 16, window.innerWidth - this.tooltip.offsetWidth - 8);
      const y = Math.min(event.clientY + 16, window.innerHeight - this.tooltip.offsetHeight - 8);
      this.tooltip.style.left = `${x}px`;
      this.tooltip.style.top = `${y}px`;
    }
  }
}

/** A key that names one violation across layouts of the same spec. */
function violationKey(v) {
  return [v.check, v.start_station, v.end_station, v.element, v.joint].join("|");
}
