// Evaluated after the load event: waits for videos, then reports what rendered, as JSON.
(async function () {
  const wait = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
  const out = {
    errors: window.__upanelProbe ? window.__upanelProbe.errors.slice() : ['probe_init.js did not run'],
    plots: [], videos: [], images: [], downloads: [], views: [], external: [], leftovers: 0
  };
  for (const v of document.querySelectorAll('video')) {
    const start = performance.now();
    while (v.readyState < 2 && !v.error && performance.now() - start < 15000) await wait(100);
    out.videos.push({ src: String(v.currentSrc || v.src).slice(0, 40), ready_state: v.readyState, width: v.videoWidth,
                      height: v.videoHeight, duration: v.duration, error: v.error ? v.error.code : 0 });
  }
  await wait(300);
  const element = document.getElementById('upanel-data');
  const data = element ? JSON.parse(element.textContent) : { plots: {} };
  const parse = (hex) => [1, 3, 5].map((i) => parseInt(hex.substr(i, 2), 16));
  for (const area of document.querySelectorAll('.plot-area[data-plot]')) {
    const id = area.getAttribute('data-plot');
    const spec = data.plots[id] || { colours: [], visibility: [] };
    const colours = spec.colours.filter((c, i) => spec.visibility[i]).map(parse);
    let seriesPixels = 0, inked = 0;
    const canvases = area.querySelectorAll('canvas');
    for (const canvas of canvases) {
      if (!canvas.width || !canvas.height) continue;
      const pixels = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
      for (let p = 0; p < pixels.length; p += 4) {
        if (pixels[p + 3] < 128) continue;
        inked++;
        for (const c of colours) {
          if (Math.abs(pixels[p] - c[0]) < 60 && Math.abs(pixels[p + 1] - c[1]) < 60 && Math.abs(pixels[p + 2] - c[2]) < 60) {
            seriesPixels++;
            break;
          }
        }
      }
    }
    out.plots.push({ id: id, canvases: canvases.length, series_pixels: seriesPixels, inked: inked,
                     width: area.clientWidth, height: area.clientHeight });
  }
  out.leftovers = document.querySelectorAll('.plot-area .no-plot').length;
  for (const container of document.querySelectorAll('.view3d-canvas')) {
    const canvas = container.querySelector('canvas');
    const view = { canvas: !!canvas, coloured_fraction: 0 };
    if (canvas && canvas.width && canvas.height) {
      const copy = document.createElement('canvas');
      copy.width = canvas.width;
      copy.height = canvas.height;
      const ctx = copy.getContext('2d');
      ctx.drawImage(canvas, 0, 0);
      const pixels = ctx.getImageData(0, 0, copy.width, copy.height).data;
      let coloured = 0;
      for (let p = 0; p < pixels.length; p += 4)
        if (pixels[p] < 235 || pixels[p + 1] < 235 || pixels[p + 2] < 235) coloured++;
      view.coloured_fraction = coloured / (pixels.length / 4);
    }
    out.views.push(view);
  }
  for (const img of document.querySelectorAll('img'))
    out.images.push({ ok: img.complete && img.naturalWidth > 0, width: img.naturalWidth, src: img.src.slice(0, 30) });
  for (const a of document.querySelectorAll('a[data-download]'))
    out.downloads.push({ id: a.getAttribute('data-download'), href: a.href.slice(0, 5), file: a.getAttribute('download') });
  for (const e of document.querySelectorAll('[src], [href]')) {
    const value = e.getAttribute('src') || e.getAttribute('href') || '';
    if (/^(https?:)?\/\//i.test(value)) out.external.push(e.tagName.toLowerCase() + ': ' + value.slice(0, 80));
  }
  out.height = document.documentElement.scrollHeight;
  out.title = document.title;
  return out;
})()
