// Evaluated after the load event (report_browser_test, PlotsReadable...): where every plot's
// titles and tick labels are drawn, the round-off labels, what the start toggle and a double-click
// do to the y range, the page's tick rule on the test's table, and the 3-D view stepping.
(async function () {
  const wait = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
  await wait(500);  // tick-label boxes are fitted after the first draw
  const box = (r) => ({ l: r.left, t: r.top, r: r.right, b: r.bottom });
  const textBox = (element) => {
    const range = document.createRange();
    range.selectNodeContents(element);
    return box(range.getBoundingClientRect());
  };
  const labels = (div, axis) =>
    Array.from(div.querySelectorAll('.dygraph-axis-label-' + axis)).map((e) => ({ text: e.textContent, box: textBox(e) }));
  const out = { errors: window.__upanelProbe ? window.__upanelProbe.errors.slice() : ['probe_init.js did not run'],
                plots: [], ticks: [], view: null, width: window.innerWidth };
  const report = window.upanelReport;
  if (!report || !report.plots) {
    out.errors.push('window.upanelReport.plots missing');
    return out;
  }
  for (const p of report.plots) {
    const g = p.graph;
    const div = g.graphDiv;
    const figure = document.getElementById(p.id + '-figure');
    const yTitle = div.querySelector('.dygraph-ylabel');
    const xTitle = div.querySelector('.dygraph-xlabel');
    let lo = Infinity, hi = -Infinity;
    for (let row = 0; row < g.numRows(); row++)
      for (let col = 1; col < g.numColumns(); col++) {
        const v = g.getValue(row, col);
        if (v !== null && isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
      }
    const entry = {
      id: p.id,
      title: figure ? figure.querySelector('.plot-title').textContent : '',
      y_title: yTitle ? textBox(yTitle) : null,
      x_title: xTitle ? textBox(xTitle) : null,
      y_ticks: labels(div, 'y'),
      x_ticks: labels(div, 'x'),
      legend: document.getElementById(p.id + '-legend').textContent,
      data_range: [lo, hi],
      y_range: g.yAxisRange(),
      x_range: g.xAxisRange()
    };
    const toggle = figure ? figure.querySelector('button[data-range-toggle]') : null;
    if (toggle) {
      entry.toggle = { shown: !toggle.hidden && toggle.offsetWidth > 0, text: toggle.textContent };
      toggle.click();
      await wait(30);
      entry.toggle.full_range = g.yAxisRange();
      entry.toggle.pressed_text = toggle.textContent;
      // A zoom, then a double-click: back to the whole run with the range the toggle chose.
      g.updateOptions({ dateWindow: [entry.x_range[0], 0.5 * (entry.x_range[0] + entry.x_range[1])], valueRange: [lo, lo + 1e-3 * (hi - lo)] });
      for (const canvas of div.querySelectorAll('canvas'))
        canvas.dispatchEvent(new MouseEvent('dblclick', { bubbles: true, cancelable: true, clientX: 5, clientY: 5 }));
      await wait(30);
      entry.toggle.after_dblclick = { y: g.yAxisRange(), x: g.xAxisRange() };
      toggle.click();
      await wait(30);
      entry.toggle.restored_range = g.yAxisRange();
    }
    out.plots.push(entry);
  }
  // The page's tick rule on the test's table (the test compares with report/format.cpp).
  out.ticks = (window.__upanelTickTable || []).map((values) => report.formatTicks(values));

  // 3-D view: to the first snapshot, one step on, and back to the last.
  const view = window.upanelView3d;
  const slider = document.getElementById('view3d-step');
  if (view && slider) {
    const canvas = document.querySelector('#view3d-canvas canvas');
    const picture = () => {
      const copy = document.createElement('canvas');
      copy.width = canvas.width;
      copy.height = canvas.height;
      const ctx = copy.getContext('2d');
      ctx.drawImage(canvas, 0, 0);
      const pixels = ctx.getImageData(0, 0, copy.width, copy.height).data;
      let sum = 0, coloured = 0;
      for (let i = 0; i < pixels.length; i += 4) {
        sum = (sum * 31 + pixels[i] * 7 + pixels[i + 1] * 3 + pixels[i + 2]) % 1000000007;
        if (pixels[i] < 235 || pixels[i + 1] < 235 || pixels[i + 2] < 235) coloured++;
      }
      return { hash: sum, coloured: coloured / (pixels.length / 4) };
    };
    const state = () => Object.assign({
      index: view.current(),
      slider: slider.value,
      time: document.getElementById('view3d-time').textContent,
      caption: document.getElementById('view3d-caption').textContent
    }, picture());
    const note = document.querySelector('.view3d-steps-note');
    out.view = { count: view.count, slider_max: slider.max, steps_note: note ? note.textContent : '', last: state() };
    slider.value = '0';
    slider.dispatchEvent(new Event('input', { bubbles: true }));
    await wait(100);
    out.view.first = state();
    document.querySelector('.view3d-steps button[data-step="1"]').click();
    await wait(100);
    out.view.next = state();
    slider.value = String(view.count - 1);
    slider.dispatchEvent(new Event('input', { bubbles: true }));
    await wait(100);
    out.view.back = state();
  }
  return out;
})()
