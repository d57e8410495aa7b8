// easement web designer: the tabs, and the start of the two views.
// The open tab is kept in the URL hash (view=alignment), beside each view's own state.
import { initDesigner } from "./designer.js";
import { initAlignment } from "./alignment.js";

const TABS = [
  { tab: "tab-designer", panel: "designer-view", key: "designer" },
  { tab: "tab-alignment", panel: "alignment-view", key: "alignment" },
];
const started = {};

function currentKey() {
  const params = new URLSearchParams(location.hash.slice(1));
  return params.get("view") === "alignment" ? "alignment" : "designer";
}

function show(key, focus = false) {
  for (const t of TABS) {
    const on = t.key === key;
    const button = document.getElementById(t.tab);
    button.setAttribute("aria-selected", String(on));
    button.tabIndex = on ? 0 : -1;
    document.getElementById(t.panel).hidden = !on;
    if (on && focus) button.focus();
  }
  const params = new URLSearchParams(location.hash.slice(1));
  if (key === "alignment") params.set("view", "alignment");
  else params.delete("view");
  history.replaceState(null, "", `${location.pathname}${location.search}#${params.toString()}`);
  if (!started[key]) {
    started[key] = true;
    if (key === "designer") initDesigner(document.getElementById("designer-view"));
    else initAlignment(document.getElementById("alignment-view"));
  }
}

for (const [i, t] of TABS.entries()) {
  const button = document.getElementById(t.tab);
  button.addEventListener("click", () => show(t.key));
  button.addEventListener("keydown", (event) => {
    // Arrow keys move between tabs (WAI-ARIA tabs pattern).
    if (event.key !== "ArrowRight" && event.key !== "ArrowLeft") return;
    const next = TABS[(i + (event.key === "ArrowRight" ? 1 : TABS.length - 1)) % TABS.length];
    show(next.key, true);
    event.preventDefault();
  });
}

show(currentKey());
