// Renders mtlx diagrams in headless Chromium and reports what happened, as
// JSON on stdout:
//   node render.mjs DIAGRAMS.json PAGE.html SHOT.png
// DIAGRAMS.json is [{"name": N, "text": MERMAID}, ...]. Each text goes
// through Mermaid's parser and renderer (the real browser bundle); the
// report gives, per diagram, the error if any and the nodes, clusters and
// edges in the rendered SVG. PAGE.html (an `mtlx graph --format html` page)
// is opened, hovered, zoomed and dragged, and screenshot to SHOT.png.
import { chromium } from 'playwright-core';
import { readFileSync } from 'node:fs';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { dirname, join, resolve } from 'node:path';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';

const here = dirname(fileURLToPath(import.meta.url));
const [diagramsPath, pagePath, shotPath] = process.argv.slice(2);
if (!diagramsPath || !pagePath || !shotPath) {
  console.error('usage: node render.mjs DIAGRAMS.json PAGE.html SHOT.png');
  process.exit(2);
}
const diagrams = JSON.parse(readFileSync(diagramsPath, 'utf8'));
const executablePath = process.env.CHROMIUM || '/usr/bin/chromium';

// The flags that work on a closed network, as root.
const browser = await chromium.launch({
  executablePath,
  args: [
    '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
  ],
});
const report = { diagrams: [], page: null };
try {
  const context = await browser.newContext({ viewport: { width: 1400, height: 900 } });
  const page = await context.newPage();
  await page.setContent('<!DOCTYPE html><html><body><div id="out"></div></body></html>');
  await page.addScriptTag({ path: join(here, 'node_modules/mermaid/dist/mermaid.min.js') });
  report.diagrams = await page.evaluate(async (diagrams) => {
    mermaid.initialize({
      startOnLoad: false, securityLevel: 'strict', maxTextSize: 50000000, maxEdges: 1000000,
      flowchart: { htmlLabels: false },
    });
    const out = [];
    for (let i = 0; i < diagrams.length; i++) {
      const d = diagrams[i];
      const entry = { name: d.name, error: null, nodes: 0, clusters: 0, edges: 0 };
      try {
        await mermaid.parse(d.text);
        const { svg } = await mermaid.render('diagram' + i, d.text);
        // Counted in the page's own (HTML) parse: Mermaid's SVG text can
        // hold HTML such as <br>, which an XML parser rejects.
        const holder = document.getElementById('out');
        holder.innerHTML = svg;
        entry.nodes = holder.querySelectorAll('g.node').length;
        entry.clusters = holder.querySelectorAll('g.cluster').length;
        entry.edges = holder.querySelectorAll('path.flowchart-link').length;
        holder.innerHTML = '';
      } catch (e) {
        entry.error = String((e && e.message) || e);
      }
      document.querySelectorAll('[id^="ddiagram"], [id^="diagram"]').forEach((n) => n.remove());
      out.push(entry);
    }
    return out;
  }, diagrams);

  const html = await context.newPage();
  const errors = [];
  html.on('pageerror', (e) => errors.push(String(e)));
  await html.goto(pathToFileURL(resolve(pagePath)).href);
  const before = await html.evaluate(() => document.querySelector('#view svg').getAttribute('viewBox'));
  const nodes = await html.evaluate(() => document.querySelectorAll('#view svg g.node').length);
  const edges = await html.evaluate(() => document.querySelectorAll('#view svg g.edge').length);
  // Hover the first node: its inputs appear in the panel.
  const first = html.locator('#view svg g.node').first();
  await first.hover();
  const tip = await html.evaluate(() => {
    const t = document.getElementById('tip');
    return { shown: getComputedStyle(t).display !== 'none', text: t.textContent };
  });
  await html.screenshot({ path: shotPath });
  // Zoom with the wheel and pan by dragging: the view box changes.
  await html.mouse.move(700, 450);
  await html.mouse.wheel(0, -400);
  const zoomed = await html.evaluate(() => document.querySelector('#view svg').getAttribute('viewBox'));
  await html.mouse.down();
  await html.mouse.move(500, 350, { steps: 4 });
  await html.mouse.up();
  const panned = await html.evaluate(() => document.querySelector('#view svg').getAttribute('viewBox'));
  report.page = { nodes, edges, tip, before, zoomed, panned, errors };
} finally {
  await browser.close();
}
process.stdout.write(JSON.stringify(report) + '\n');
