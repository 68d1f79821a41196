//! One self-contained HTML page: the [SVG](super::svg) inline, pan (drag)
//! and zoom (wheel, or the + / − / fit buttons) by a few lines of inline
//! script, and a panel listing a node's inputs while the pointer is over it.
//! Nothing is fetched: the page works from a file, offline.

use super::Direction;
use super::model::Diagram;
use super::svg;
use crate::xml::escape::escape_text_into;

const STYLE: &str = r#"
html, body { margin: 0; height: 100%; font-family: system-ui, sans-serif; background: #f7f8fa; }
header { position: fixed; top: 0; left: 0; right: 0; height: 36px; display: flex; align-items: center;
  gap: 8px; padding: 0 12px; background: #223; color: #eef; font-size: 14px; z-index: 2; }
header .title { flex: 1; white-space: nowrap; overflow: hidden; text-overflow: ellipsis; }
header button { background: #445; color: #fff; border: 0; border-radius: 4px; padding: 3px 10px; cursor: pointer; }
#view { position: fixed; top: 36px; left: 0; right: 0; bottom: 0; overflow: hidden; cursor: grab; }
#view.dragging { cursor: grabbing; }
#view svg { width: 100%; height: 100%; }
#tip { position: fixed; display: none; max-width: 480px; padding: 8px 10px; background: #fff; border: 1px solid #99a;
  border-radius: 6px; box-shadow: 0 2px 8px rgba(0,0,0,.2); font: 12px ui-monospace, Menlo, Consolas, monospace;
  white-space: pre; pointer-events: none; z-index: 3; }
g.node { cursor: default; }
g.node:hover rect { stroke: #e60; stroke-width: 2.5; }
"#;

const SCRIPT: &str = r#"
(function () {
  var view = document.getElementById('view');
  var svg = view.querySelector('svg');
  var tip = document.getElementById('tip');
  var full = svg.viewBox.baseVal;
  var box = { x: full.x, y: full.y, w: full.width, h: full.height };
  var home = { x: box.x, y: box.y, w: box.w, h: box.h };
  svg.removeAttribute('width');
  svg.removeAttribute('height');
  function apply() { svg.setAttribute('viewBox', box.x + ' ' + box.y + ' ' + box.w + ' ' + box.h); }
  function scale() {
    var r = svg.getBoundingClientRect();
    return Math.max(box.w / r.width, box.h / r.height);
  }
  function zoom(factor, cx, cy) {
    var r = svg.getBoundingClientRect();
    var s = scale();
    var ox = box.x + (box.w - r.width * s) / 2, oy = box.y + (box.h - r.height * s) / 2;
    var px = ox + (cx - r.left) * s, py = oy + (cy - r.top) * s;
    box.x = px - (px - box.x) * factor; box.y = py - (py - box.y) * factor;
    box.w *= factor; box.h *= factor;
    apply();
  }
  view.addEventListener('wheel', function (e) {
    e.preventDefault();
    zoom(e.deltaY > 0 ? 1.15 : 1 / 1.15, e.clientX, e.clientY);
  }, { passive: false });
  var drag = null;
  view.addEventListener('pointerdown', function (e) {
    drag = { x: e.clientX, y: e.clientY };
    view.classList.add('dragging');
    view.setPointerCapture(e.pointerId);
  });
  view.addEventListener('pointermove', function (e) {
    if (!drag) return;
    var s = scale();
    box.x -= (e.clientX - drag.x) * s; box.y -= (e.clientY - drag.y) * s;
    drag = { x: e.clientX, y: e.clientY };
    apply();
  });
  function stop() { drag = null; view.classList.remove('dragging'); }
  view.addEventListener('pointerup', stop);
  view.addEventListener('pointercancel', stop);
  function centre() { var r = view.getBoundingClientRect(); return [r.left + r.width / 2, r.top + r.height / 2]; }
  document.getElementById('zoom-in').onclick = function () { var c = centre(); zoom(1 / 1.25, c[0], c[1]); };
  document.getElementById('zoom-out').onclick = function () { var c = centre(); zoom(1.25, c[0], c[1]); };
  document.getElementById('fit').onclick = function () { box = { x: home.x, y: home.y, w: home.w, h: home.h }; apply(); };
  // Hover: the node's <title> (its inputs) in a panel beside the pointer.
  Array.prototype.forEach.call(svg.querySelectorAll('g.node'), function (g) {
    var t = g.querySelector('title');
    if (!t) return;
    g.dataset.tip = t.textContent;
    t.remove();
    g.addEventListener('pointerenter', function () { tip.textContent = g.dataset.tip; tip.style.display = 'block'; });
    g.addEventListener('pointermove', function (e) {
      var x = e.clientX + 14, y = e.clientY + 14;
      if (x + tip.offsetWidth > innerWidth) x = Math.max(0, e.clientX - 14 - tip.offsetWidth);
      if (y + tip.offsetHeight > innerHeight) y = Math.max(0, e.clientY - 14 - tip.offsetHeight);
      tip.style.left = x + 'px'; tip.style.top = y + 'px';
    });
    g.addEventListener('pointerleave', function () { tip.style.display = 'none'; });
  });
})();
"#;

/// The HTML page of `diagram`, titled `title` (the document's name, say).
pub fn render(diagram: &Diagram, direction: Direction, title: &str) -> String {
    let svg = svg::render(diagram, direction);
    let mut escaped = String::with_capacity(title.len());
    escape_text_into(&mut escaped, title);
    let title = escaped;
    let summary =
        format!("{} nodes, {} edges, {} nodegraphs", diagram.nodes.len(), diagram.edges.len(), diagram.clusters.len());
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{title}</title>\n\
         <style>{STYLE}</style>\n</head>\n<body>\n<header><span class=\"title\">{title} — {summary}</span>\
         <button id=\"zoom-in\" title=\"Zoom in\">+</button><button id=\"zoom-out\" title=\"Zoom out\">−</button>\
         <button id=\"fit\" title=\"Fit\">fit</button></header>\n<div id=\"view\">\n{svg}</div>\n<div id=\"tip\"></div>\n\
         <script>{SCRIPT}</script>\n</body>\n</html>\n"
    )
}
