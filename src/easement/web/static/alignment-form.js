// easement web page, Alignment view: the form — the route's fields, the PI table (a spec by PIs) or the element
// table (a spec by elements: another tool's IFC or LandXML file, or an [[element]] spec), the VPI table, the
// file box of another tool's file, and the edits that change the form itself (a PI's type, an element's type, a
// transition's family, a VPI's curve, rows added, moved and removed).  Its fields are built by fields.js, as the
// designer's are.
import { html } from "./common.js";
import { errorSlot, field, fieldText, labelled, stationMetres } from "./fields.js";
import { ALIGNMENT_ACCEPT } from "./files.js";
import { clone, getPath, isTable, keys } from "./alignment-route.js";

export const PI_TYPES = [
  ["arc", "arc"], ["transition-arc-transition", "transition–arc–transition"], ["transition", "general transition"],
];
export const CASES = [["a", "a (G²)"], ["d", "d (G³)"]];
export const FORMS = [["bezier", "Bézier"], ["bspline", "B-spline"]];
export const VPI_CURVES = [["", "none"], ["parabola", "parabola"], ["polynomial", "polynomial"]];
export const ELEMENT_TYPES = [["line", "line"], ["arc", "arc"], ["transition", "transition"]];
/** The cases of an element of the paper's polynomial (easement.app.element_spec): e is the general transition. */
export const ELEMENT_CASES = [...CASES, ["e", "e (general, straight to straight)"]];
/** The general transition's own keys (case e), and the keys the other cases have instead. */
const GENERAL_KEYS = ["deflection", "min_radius", "t1", "t2"];
const NOT_GENERAL_KEYS = ["shape", "start_radius", "end_radius"];
/** Keys of a transition of the paper's polynomial only, and of a Viennese bend only (dropped when the family
 * changes: the parser refuses them on another family). */
const POLYNOMIAL_KEYS = ["case", "form", "shape", "length_kind", ...GENERAL_KEYS];
const VIENNESE_KEYS = ["cant", "start_cant", "end_cant", "rail_head_distance", "centre_of_gravity_height"];
/** An element's own start point and bearing: [key, label, unit]. */
const START_FIELDS = [["easting", "easting", "m"], ["northing", "northing", "m"], ["bearing", "bearing", "°"]];
/** Keys an element of each type has (its own `start` is kept whatever the type). */
const ELEMENT_KEYS = {
  line: ["length"], arc: ["radius", "length"],
  transition: ["family", "start_radius", "end_radius", "length", ...POLYNOMIAL_KEYS, ...VIENNESE_KEYS],
};

/** Whether a spec lists elements ([[element]]) instead of PIs. */
export function byElements(spec) {
  return isTable(spec) && Array.isArray(spec.element);
}

/** The form's methods of AlignmentView (alignment-view.js). */
export class FormPart {
  /** A text input for a spec path and its error slot (fields.js); `label` names it for assistive technology. */
  input(path, label, { kind = "number", placeholder = null } = {}) {
    const { el, error } = field(path, { label, kind, placeholder, value: getPath(this.spec || {}, path) });
    return [el, error];
  }

  /** A select for a spec path and its error slot; `structural` selects re-draw the form when they change. */
  select(path, label, options, { structural = null, fallback = "" } = {}) {
    const value = getPath(this.spec || {}, path) ?? fallback;
    const { el, error } = field(path, { label, kind: "choice", options, value,
      attrs: { "data-structural": structural } });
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
      const placeholder = path === "start_station" ? "0+000" : null;  // comfort_limit's: showDefaults
      const [el, error] = this.input(path, label, { kind, placeholder });
      const row = labelled(label, el, "row");
      this.routeFields.append(row, error);
      this.routeInputs[path] = { el, error, text: row.firstChild };
    }
    this.routeFields.append(this.minRadiusNote);
    const ends = html("div", { class: "ends" });
    this.endBoxes = {};
    for (const end of ["start", "end"]) {
      const box = html("fieldset", { class: "end" }, [html("legend", {}, [], end === "start" ? "Start (POB)" : "End (POE)")]);
      for (const axis of ["easting", "northing"]) {
        const [el, error] = this.input(`${end}.${axis}`, `${end} ${axis} (m)`);
        box.append(labelled(`${axis} (m)`, el), error);
      }
      ends.append(box);
      this.endBoxes[end] = box;
    }
    // A spec by elements starts at a point and a bearing, and ends where its last element ends.
    const [bearing, bearingError] = this.input("start.bearing", "start bearing (degrees from north)");
    this.bearingRow = html("div", { class: "bearing" }, [labelled("bearing (°)", bearing), bearingError]);
    this.endBoxes.start.append(this.bearingRow);
    this.pointFields.append(ends);
  }

  /** The file box: another tool's IFC or LandXML file, the chooser of its alignments and the reader's warnings. */
  buildFileFields() {
    this.fileInput = html("input", {
      type: "file", accept: ALIGNMENT_ACCEPT, id: "alignment-file-input", "data-field": "file.data",
      "data-structural": "file", "aria-describedby": "alignment-file-input-error",
    });
    const inputError = errorSlot("file.data", "alignment-file-input-error");
    const { el, error } = field("file.name", { kind: "choice", options: [], id: "alignment-file-choice",
      label: "alignment of the file", attrs: { "data-structural": "file" } });
    this.fileChoice = el;
    this.fileChoiceRow = html("div", { hidden: true }, [labelled("alignment", el, "row"), error]);
    this.fileWarnings = html("ul", { class: "file-warnings", id: "alignment-file-warnings" });
    this.fileWarningsBox = html("details", { class: "file-warnings-box", hidden: true }, [
      html("summary", { id: "alignment-file-warnings-summary" }), this.fileWarnings]);
    this.fileFields = html("fieldset", { id: "alignment-file-fields" }, [
      html("legend", {}, [], "Alignment file of another tool (IFC 4.3, LandXML 1.2)"),
      labelled("file (.ifc, .xml; or a spec .toml, .json)", this.fileInput, "row"), inputError,
      this.fileChoiceRow, this.fileWarningsBox,
    ]);
  }

  /** The element table of a spec by elements (hidden for a spec by PIs). */
  buildElementFields() {
    this.elementTable = html("table", { class: "al-table element-table", "aria-label": "Elements" });
    this.addElementButton = html("button", { type: "button", title: "Add a line after the last element",
      "data-action": "add-element" }, [], "Add element");
    this.elementFields = html("fieldset", { id: "alignment-element-fields", hidden: true }, [
      html("legend", {}, [], "Elements (from the start point and bearing)"),
      html("div", { class: "table-scroll" }, [this.elementTable]),
      html("div", { class: "row-buttons" }, [this.addElementButton]),
    ]);
  }

  /**
   * The other tool's file being edited ({name, data, names, format, alignment, warnings}), or null: the file box
   * shows the chooser of its alignments (when it has several) and the reader's warnings.
   */
  setSource(source) {
    this.sourceFile = source;
    if (!source) this.fileInput.value = "";
    const names = source ? source.names : [];
    this.fileChoice.replaceChildren(...names.map((n) => html("option", { value: n }, [], n)));
    if (source) this.fileChoice.value = source.alignment;
    this.fileChoiceRow.hidden = names.length < 2;
    const warnings = source ? source.warnings : [];
    this.fileWarnings.replaceChildren(...warnings.map((w) => html("li", {}, [], w)));
    this.fileWarningsBox.hidden = !warnings.length;
    this.fileWarningsBox.open = warnings.length > 0 && warnings.length <= 3;
    this.fileWarningsBox.firstChild.textContent =
      `${warnings.length} warning${warnings.length === 1 ? "" : "s"} of the file's reader`;
  }

  /** [[value, text], ...] of the family selects: GET /api/families, or only `current` before it is in. */
  familyOptions(current) {
    if (this.families) return this.families.map((f) => [f.name, f.name === "polynomial" ? "polynomial (paper)" : f.name]);
    return [[current, current]];
  }

  /** A family select for spec path `path` (a transition's family), its law in the title. */
  familySelect(path, label) {
    const value = getPath(this.spec || {}, path) ?? "polynomial";
    const pair = this.select(path, label, this.familyOptions(value), { structural: "family", fallback: "polynomial" });
    const law = this.families && this.families.find((f) => f.name === value);
    if (law) pair[0].title = `${law.name}: ${law.formula}`;
    return pair;
  }

  /** Show the server's default comfort limit (GET /api/limits `defaults`) in its empty input. */
  showDefaults(defaults) {
    this.routeInputs.comfort_limit.el.placeholder = fieldText(defaults.comfort_limit);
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
      if (input.closest("table") || input.dataset.structural) continue;
      const value = getPath(spec, input.dataset.field);
      input.value = value === undefined || value === null ? "" : String(value);
    }
    // By elements: the start's bearing and the element table; by PIs: the end point and the PI table.
    const elements = byElements(spec);
    this.piFields.hidden = elements;
    this.elementFields.hidden = !elements;
    this.endBoxes.end.hidden = elements;
    this.bearingRow.hidden = !elements;
    for (const el of this.endBoxes.end.querySelectorAll("input")) el.disabled = elements;
    for (const el of this.bearingRow.querySelectorAll("input")) el.disabled = !elements;
    if (elements) {
      this.piTable.replaceChildren();
      this.renderElements();
    } else {
      this.elementTable.replaceChildren();
      this.renderPis();
    }
    this.renderVpis();
    this.renderCrossfall();  // the cant or superelevation fields (alignment-crossfall.js)
  }

  renderElements() {
    const elements = this.spec.element;
    const head = html("thead", {}, [html("tr", {}, [
      html("th", { scope: "col" }, [], "#"), html("th", { scope: "col" }, [], "type"),
      html("th", { scope: "col" }, [], "family"), html("th", { scope: "col" }, [], "start radius (m)"),
      html("th", { scope: "col" }, [], "end radius (m)"), html("th", { scope: "col" }, [], "length (m)"),
      html("th", { scope: "col" }, [html("span", { class: "sr-only" }, [], "insert, remove")]),
    ])]);
    const bodies = elements.map((element, i) => this.elementRows(element, i, elements.length));
    if (!elements.length) {
      bodies.push(html("tbody", {}, [html("tr", {}, [html("td", { colspan: 7, class: "empty" }, [],
        "No elements. Add one: a line, an arc or a transition.")])]));
    }
    this.elementTable.replaceChildren(head, ...bodies);
  }

  elementRows(element, i, count) {
    const p = `element[${i}]`;
    const table = isTable(element) ? element : {};
    const errors = [];
    const cell = ([el, error], span = 1) => {
      errors.push(error);
      return html("td", { colspan: span > 1 ? span : null }, [el]);
    };
    const none = (text = "–") => html("td", { class: "none" }, [], text);
    const act = (text, action, label, disabled = false) => html("button", {
      type: "button", class: "icon", "data-action": action, "data-index": i, "aria-label": label, title: label,
      disabled,
    }, [], text);
    const type = cell(this.select(`${p}.type`, `element ${i} type`, ELEMENT_TYPES, { structural: "element-type" }));
    const cells = [html("th", { scope: "row", class: "index" }, [], String(i)), type];
    if (table.type === "transition") {
      cells.push(cell(this.familySelect(`${p}.family`, `element ${i} family`)),
        cell(this.input(`${p}.start_radius`, `element ${i} start radius (m)`, { kind: "radius", placeholder: "∞" })),
        cell(this.input(`${p}.end_radius`, `element ${i} end radius (m)`, { kind: "radius", placeholder: "∞" })));
    } else if (table.type === "arc") {
      cells.push(none(), cell(this.input(`${p}.radius`, `element ${i} radius (m)`, { kind: "radius" }), 2));
    } else {
      cells.push(none(), none("∞"), none("∞"));
    }
    cells.push(cell(this.input(`${p}.length`, `element ${i} length (m)`)), html("td", { class: "row-actions" }, [
      act("+", "element-insert", `Insert an element after element ${i}`),
      act("✕", "element-remove", `Remove element ${i}`, count <= 1),
    ]));
    return html("tbody", { class: "element-row", "data-element": i, "data-error-scope": p }, [
      html("tr", {}, cells),
      html("tr", { class: "element-detail" }, [html("td", {}),
        html("td", { colspan: 6 }, [this.elementParams(table, i, errors)])]),
      html("tr", { class: "error-row" }, [html("td", { colspan: 7 }, errors)]),
    ]);
  }

  /**
   * The other keys of element i (easement.app.element_spec): a polynomial's case, form and shape C (case e: its
   * deflection and smallest radius or tangent lengths), a Viennese bend's cant at start and end, rail head
   * distance and centre-of-gravity height, and any element's own start point and bearing.  Their error slots
   * join `errors`.
   */
  elementParams(table, i, errors) {
    const p = `element[${i}]`;
    const params = html("div", { class: "params element-params" });
    const param = (label, [el, error], span = 1) => {
      errors.push(error);
      params.append(labelled(label, el, `param span-${span}`));
    };
    if (table.type === "transition" && table.family === "polynomial") {
      param("case", this.select(`${p}.case`, `element ${i} case`, ELEMENT_CASES,
        { structural: "element-case", fallback: "a" }), 2);
      param("form", this.select(`${p}.form`, `element ${i} form`, FORMS, { fallback: "bezier" }));
      if (table.case === "e") {
        param("deflection (°)", this.input(`${p}.deflection`, `element ${i} deflection (degrees, + left)`));
        param("min radius (m)", this.input(`${p}.min_radius`, `element ${i} smallest radius (m)`));
        param("t1 (m)", this.input(`${p}.t1`, `element ${i} t1 (m)`));
        param("t2 (m)", this.input(`${p}.t2`, `element ${i} t2 (m)`));
      } else {
        param("shape C", this.input(`${p}.shape`, `element ${i} shape C`, { placeholder: "0.5" }));
      }
    } else if (table.type === "transition" && table.family === "viennese-bend") {
      param("start cant (m)", this.input(`${p}.start_cant`, `element ${i} cant at the start (m)`, { placeholder: "0" }));
      param("end cant (m)", this.input(`${p}.end_cant`, `element ${i} cant at the end (m)`, { placeholder: "0" }));
      param("rail heads (m)", this.input(`${p}.rail_head_distance`, `element ${i} rail head distance (m)`,
        { placeholder: "1.5" }));
      param("CG height (m)", this.input(`${p}.centre_of_gravity_height`,
        `element ${i} centre of gravity height (m)`, { placeholder: "0" }));
    }
    const own = html("input", { type: "checkbox", "data-structural": "element-start", "data-index": i,
      id: `al-control-${++this.uid}`, "aria-label": `element ${i} has its own start point and bearing` });
    own.checked = isTable(table.start);
    params.append(html("label", { class: "check inline param span-2" }, [own, "own start"]));
    if (own.checked) {
      for (const [key, label, unit] of START_FIELDS) {
        param(`${label} (${unit})`, this.input(`${p}.start.${key}`, `element ${i} start ${label} (${unit})`));
      }
    }
    return params;
  }

  /** Where element i started in the last layout: {easting, northing, bearing} (m, m, degrees), rounded, or null. */
  elementStart(i) {
    const e = this.result && this.result.drawing.elements[i];
    if (!e || e.points.length < 2) return null;
    const [[e0, n0], [e1, n1]] = e.points;
    const round = (v, d) => Math.round(v * 10 ** d) / 10 ** d;
    const bearing = ((Math.atan2(e1 - e0, n1 - n0) * 180) / Math.PI + 360) % 360;
    return { easting: round(e0, 3), northing: round(n0, 3), bearing: round(bearing, 6) };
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
      params.append(labelled(label, el, `param span-${span}`));
    };
    const table = isTable(pi) ? pi : {};
    const general = table.type === "transition";
    param("type", this.select(`${p}.type`, `PI ${i} type`, PI_TYPES, { structural: "pi-type" }), general ? 2 : 3);
    if (general) {
      param("form", this.select(`${p}.form`, `PI ${i} form`, FORMS, { fallback: "bezier" }), 2);
      const tangents = table.t1 !== undefined || table.t2 !== undefined;
      const solve = html("select", { "data-structural": "pi-solve", "data-index": i, id: `al-control-${++this.uid}` },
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
            type: "checkbox", "data-structural": "pi-exit", "data-index": i, id: `al-control-${++this.uid}`,
          });
          same.checked = !isTable(table.exit);
          heading.append(html("label", { class: "check inline" }, [same, "same as entry"]));
          if (same.checked) continue;
        }
        param("length (m)", this.input(`${t}.length`, `PI ${i} ${end} length (m)`));
        param("family", this.familySelect(`${t}.family`, `PI ${i} ${end} family`), 3);
        const family = getPath(table, `${end}.family`) ?? "polynomial";
        if (family !== "polynomial") continue;  // a family's length is its arc length: no case, form or shape
        param("case", this.select(`${t}.case`, `PI ${i} ${end} case`, CASES, { fallback: "a" }));
        param("form", this.select(`${t}.form`, `PI ${i} ${end} form`, FORMS, { fallback: "bezier" }));
        param("shape C", this.input(`${t}.shape`, `PI ${i} ${end} shape C`, { placeholder: "0.5" }), 2);
      }
    }
    return html("tbody", { class: "pi-row", "data-pi": i, "data-error-scope": p }, [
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
      return html("tbody", { class: "vpi-row", "data-vpi": i, "data-error-scope": p }, [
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
    } else if (kind === "family") {
      const holder = getPath(spec, el.dataset.field.replace(/\.family$/, ""));
      if (isTable(holder)) this.switchFamily(holder, el.value, el.dataset.field.startsWith("pi["));
    } else if (kind === "element-case") {
      const element = spec.element[keys(el.dataset.field)[1]];
      this.switchCase(element, el.value);
    } else if (kind === "element-start") {
      const element = spec.element[Number(el.dataset.index)];
      const stash = this.stashes.get(element) || {};
      if (el.checked) element.start = stash.start ?? this.elementStart(Number(el.dataset.index))
        ?? { easting: 0, northing: 0, bearing: 90 };
      else { stash.start = element.start; delete element.start; }
      this.stashes.set(element, stash);
    } else if (kind === "element-type") {
      this.switchElementType(spec.element[keys(el.dataset.field)[1]], el.value);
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

  /**
   * A transition's family changed: the keys of the family it had that the new one refuses are put aside (a
   * polynomial's case, form and shape; a Viennese bend's cant), and come back if it is chosen again.  A PI's
   * entry or exit of the paper's polynomial leaves `family` out, as the spec files do.
   */
  switchFamily(table, family, pi) {
    const stash = this.stashes.get(table) || {};
    const refused = [...(family === "polynomial" ? [] : POLYNOMIAL_KEYS), ...(family === "viennese-bend" ? [] : VIENNESE_KEYS)];
    for (const k of refused) if (table[k] !== undefined) { stash[k] = table[k]; delete table[k]; }
    for (const [k, v] of Object.entries(stash)) {
      if (!refused.includes(k) && table[k] === undefined) { table[k] = v; delete stash[k]; }
    }
    if (pi && family === "polynomial") delete table.family;
    else table.family = family;
    this.stashes.set(table, stash);
  }

  /**
   * A polynomial element's case changed: to or from the general transition (case e, straight to straight: its
   * deflection and smallest radius or tangent lengths, no radii and no shape), the keys the other refuses are
   * put aside and come back when it is chosen again.
   */
  switchCase(element, value) {
    const stash = this.stashes.get(element) || {};
    const general = value === "e";
    const [refused, wanted] = general ? [NOT_GENERAL_KEYS, GENERAL_KEYS] : [GENERAL_KEYS, NOT_GENERAL_KEYS];
    for (const k of refused) if (element[k] !== undefined) { stash[k] = element[k]; delete element[k]; }
    for (const k of wanted) if (stash[k] !== undefined && element[k] === undefined) { element[k] = stash[k]; delete stash[k]; }
    if (general && element.deflection === undefined) element.deflection = 20;
    if (general && element.min_radius === undefined && element.t1 === undefined) element.min_radius = 500;
    if (!general && element.start_radius === undefined && element.end_radius === undefined) element.end_radius = 1000;
    element.case = value;
    this.stashes.set(element, stash);
  }

  /** An element's type changed: its keys for the new type, from what it had (or put aside) and its neighbours. */
  switchElementType(element, type) {
    const stash = this.stashes.get(element) || {};
    for (const k of Object.keys(element)) {
      if (!["type", "start"].includes(k)) { stash[k] = element[k]; delete element[k]; }
    }
    element.type = type;
    const radius = stash.radius ?? (typeof stash.end_radius === "number" ? stash.end_radius : null)
      ?? (typeof stash.start_radius === "number" ? stash.start_radius : null) ?? 1000;
    for (const k of ELEMENT_KEYS[type]) if (stash[k] !== undefined) element[k] = stash[k];
    if (type === "arc" && element.radius === undefined) element.radius = radius;
    if (type === "transition") {
      if (element.family === undefined) element.family = "clothoid";
      if (element.start_radius === undefined && element.end_radius === undefined) element.end_radius = radius;
    }
    if (element.length === undefined) element.length = 100;
    this.stashes.set(element, stash);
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
    const start = stationMetres(this.spec.start_station ?? 0) || 0;
    const end = this.result ? Math.ceil(this.result.end_station / 10) * 10 : start + 1000;
    return { vpi: [{ station: start, elevation: 100 }, { station: end, elevation: 100 }] };
  }

  action(action, i) {
    const spec = this.spec;
    if (!Array.isArray(spec.pi) && !byElements(spec)) spec.pi = [];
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
    } else if (action === "element-insert" || action === "add-element" || action === "element-remove") {
      const elements = spec.element;
      if (action === "element-remove") {
        elements.splice(i, 1);
        focus = `[data-action="element-remove"][data-index="${Math.min(i, elements.length - 1)}"]`;
      } else {
        const at = action === "add-element" ? elements.length : i + 1;
        elements.splice(at, 0, { type: "line", length: 100 });
        focus = `[data-field="element[${at}].length"]`;
      }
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
    const s = (v) => (isTable(v) ? stationMetres(v.station) : NaN);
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
}
