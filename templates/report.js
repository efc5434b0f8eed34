// upanel report: plot set-up from the page's data (CSV text and options made by the report
// code), CSV downloads, legends with series toggles, the start-transient toggle, print sizing.
// Numbers are formatted by the report code (tables, captions, legends); the ticks and hover
// read-outs dygraphs chooses at run time get report/format.cpp's rules, ported below.
(function () {
  'use strict';

  var dataElement = document.getElementById('upanel-data');
  var data = dataElement ? JSON.parse(dataElement.textContent) : { plots: {}, downloads: {} };
  var graphs = [];

  /** RFC 4180 fields of one CSV line. */
  function splitLine(line) {
    var fields = [], field = '', quoted = false;
    for (var i = 0; i < line.length; i++) {
      var ch = line.charAt(i);
      if (quoted) {
        if (ch === '"') {
          if (line.charAt(i + 1) === '"') { field += '"'; i++; } else { quoted = false; }
        } else { field += ch; }
      } else if (ch === '"') { quoted = true; }
      else if (ch === ',') { fields.push(field); field = ''; }
      else { field += ch; }
    }
    fields.push(field);
    return fields;
  }

  /** Text -> number as loads.csv writes them; empty and NaN cells are gaps (null). */
  function cellValue(text) {
    if (text === '' || text === 'nan' || text === 'NaN') return null;
    if (text === 'inf') return Infinity;
    if (text === '-inf') return -Infinity;
    var v = Number(text);
    return isNaN(v) ? null : v;
  }

  function parseCsv(text) {
    var lines = text.split('\n').filter(function (l) { return l.length > 0; });
    var labels = splitLine(lines[0]);
    var rows = [];
    for (var i = 1; i < lines.length; i++) rows.push(splitLine(lines[i]).map(cellValue));
    return { labels: labels, rows: rows };
  }

  /** Text for a place where the plotting library writes innerHTML (axis labels, series names):
   *  user strings (case names, validation labels) must stay text there. */
  function escapeHtml(text) {
    return String(text).replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;')
      .replace(/"/g, '&quot;').replace(/'/g, '&#39;');
  }

  // --- numbers: report/format.cpp's format_significant and format_ticks ----------------------

  /** Relative tolerance of the tick arithmetic (format.hpp kTickTolerance). */
  var kTickTolerance = 1e-6;
  /** Exact powers of ten (format.cpp pow10): both sides scale by the same factors. */
  var kPowers = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22];
  function pow10(k) { return k >= 0 && k <= 22 ? kPowers[k] : Math.pow(10, k); }
  function scaled(v, e) { return e < 0 ? v * pow10(-e) : v / pow10(e); }
  function exponentOf(a) {
    var e = Math.floor(Math.log10(a));
    var m = scaled(a, e);
    if (m >= 10) e++;
    if (m < 1) e--;
    return e;
  }
  function decimalsForStep(step) {
    for (var d = 0; d < 15; d++) {
      var x = step * pow10(d);
      if (Math.abs(x - Math.round(x)) <= kTickTolerance * x) return d;
    }
    return 15;
  }
  function stripZeros(text) {
    var e = text.search(/[eE]/);
    var mantissa = e < 0 ? text : text.slice(0, e), exponent = e < 0 ? '' : text.slice(e);
    if (mantissa.indexOf('.') >= 0) mantissa = mantissa.replace(/0+$/, '').replace(/\.$/, '');
    return mantissa + exponent;
  }
  function cleanFixed(v, decimals) {
    var text = stripZeros(v.toFixed(decimals));
    return text === '-0' ? '0' : text;
  }
  function nonFinite(v) { return isNaN(v) ? 'NaN' : (v > 0 ? '\u221e' : '\u2212\u221e'); }
  function isNegativeZeroText(text) { return /^-[0.]*$/.test(text); }

  /** `digits` significant digits: plain for 1e-3 <= |v| < 1e6, else "6.58e-9". */
  function formatSignificant(v, digits) {
    if (!isFinite(v)) return nonFinite(v);
    if (v === 0) return '0';
    var a = Math.abs(v), text;
    if (a >= 1e-3 && a < 1e6) {
      var exponent = Math.floor(Math.log10(a));
      text = stripZeros(v.toFixed(Math.max(0, digits - 1 - exponent)));
    } else {
      text = stripZeros(v.toExponential(digits - 1));
    }
    return isNegativeZeroText(text) ? text.slice(1) : text;
  }

  /** Labels of one axis's ticks: the notation chosen once by the largest |tick|, only the digits the step needs. */
  function formatTicks(values) {
    var step = 0, largest = 0, i;
    for (i = 0; i < values.length; i++) {
      if (!isFinite(values[i])) continue;
      largest = Math.max(largest, Math.abs(values[i]));
      if (i === 0 || !isFinite(values[i - 1])) continue;
      var d = Math.abs(values[i] - values[i - 1]);
      if (d > 0 && (step === 0 || d < step)) step = d;
    }
    if (step === 0) step = largest;
    var plain = largest >= 1e-3 && largest < 1e6;
    return values.map(function (v) {
      if (!isFinite(v)) return nonFinite(v);
      if (Math.abs(v) <= kTickTolerance * step) return '0';
      if (plain) return cleanFixed(v, decimalsForStep(step));
      var e = exponentOf(Math.abs(v));
      var mantissa = cleanFixed(scaled(v, e), decimalsForStep(scaled(step, e)));
      if (mantissa === '10' || mantissa === '-10') {
        e++;
        mantissa = cleanFixed(scaled(v, e), decimalsForStep(scaled(step, e)));
      }
      return mantissa + (e < 0 ? 'e-' : 'e+') + Math.abs(e);
    });
  }

  /** CSV downloads: plots and tables name their data by id. */
  function setUpDownloads() {
    var links = document.querySelectorAll('a[data-download]');
    for (var i = 0; i < links.length; i++) {
      var id = links[i].getAttribute('data-download');
      var entry = data.plots[id] || data.downloads[id];
      if (!entry) continue;
      var blob = new Blob([entry.csv], { type: 'text/csv;charset=utf-8' });
      links[i].href = URL.createObjectURL(blob);
    }
  }

  /** Legend under a plot: a swatch, the name and a hover read-out per series, with a toggle. */
  function buildLegend(element, labels, spec, graph) {
    var readouts = [];
    var x = document.createElement('span');
    x.className = 'readout x-readout';
    element.appendChild(x);
    for (var i = 1; i < labels.length; i++) {
      var label = document.createElement('label');
      var box = document.createElement('input');
      box.type = 'checkbox';
      box.checked = spec.visibility[i - 1];
      box.setAttribute('data-series', String(i - 1));
      box.addEventListener('change', function (event) {
        graph.setVisibility(Number(event.target.getAttribute('data-series')), event.target.checked);
        event.target.parentNode.classList.toggle('off', !event.target.checked);
      });
      var swatch = document.createElement('span');
      swatch.className = 'swatch' + (spec.dashed[i - 1] ? ' dashed' : '');
      swatch.style.borderColor = spec.colours[i - 1];
      var name = document.createElement('span');
      name.textContent = labels[i];
      var readout = document.createElement('span');
      readout.className = 'readout';
      if (!box.checked) label.classList.add('off');
      label.appendChild(box);
      label.appendChild(swatch);
      label.appendChild(name);
      var zeroText = spec.zero && spec.zero[i - 1];
      if (zeroText) {
        var note = document.createElement('span');
        note.className = 'zero-note';
        note.textContent = zeroText;
        label.appendChild(note);
      }
      label.appendChild(readout);
      element.appendChild(label);
      readouts.push(readout);
    }
    return { x: x, series: readouts };
  }

  /** Pixels between the y-axis title and the widest tick label. */
  var kTitleGap = 4;
  /** Tick labels of one axis in formatTicks' notation (dygraphs chooses the values). */
  function ticker(a, b, pixels, opts, graph, vals) {
    var ticks = Dygraph.numericTicks(a, b, pixels, opts, graph, vals);
    var lo = Math.min(a, b), hi = Math.max(a, b), slack = kTickTolerance * (hi - lo);
    var shown = ticks.filter(function (t) { return t.v >= lo - slack && t.v <= hi + slack; });
    var labels = formatTicks(shown.map(function (t) { return t.v; }));
    ticks.forEach(function (t) { t.label = ''; });
    shown.forEach(function (t, k) { t.label = labels[k]; });
    return ticks;
  }

  var measureContext = null;
  /** Width [px] of the widest text in `texts` drawn in `element`'s font. */
  function textWidth(texts, element) {
    if (!measureContext) measureContext = document.createElement('canvas').getContext('2d');
    var style = window.getComputedStyle(element);
    measureContext.font = style.fontWeight + ' ' + style.fontSize + ' ' + style.fontFamily;
    var widest = 0;
    texts.forEach(function (t) { widest = Math.max(widest, measureContext.measureText(t).width); });
    return widest;
  }

  /** The y tick labels' box wide enough for the widest label and the axis title left of it:
   *  dygraphs reserves no room for the title, which would otherwise overlap long labels. */
  function fitLabelWidth(graph, state) {
    var div = graph.graphDiv;
    var labels = div.querySelectorAll('.dygraph-axis-label-y');
    var title = div.querySelector('.dygraph-ylabel');
    if (labels.length === 0) return;
    var texts = [];
    for (var i = 0; i < labels.length; i++) texts.push(labels[i].textContent);
    var titleRight = title ? title.getBoundingClientRect().right - div.getBoundingClientRect().left : 0;
    // A label ends axisTickSize left of the plot area, which starts at axisLabelWidth + 2 axisTickSize.
    var tick = graph.getOptionForAxis('axisTickSize', 'y');
    var needed = Math.ceil(textWidth(texts, labels[0]) + Math.max(0, titleRight) + kTitleGap - tick);
    var current = graph.getOptionForAxis('axisLabelWidth', 'y');
    if (Math.abs(needed - current) < 1 || state.fitting > 4) return;
    state.fitting++;
    setTimeout(function () {
      graph.updateOptions({ axes: { y: { axisLabelWidth: needed } } });
      state.fitting = 0;
    }, 0);
  }

  function makePlot(element) {
    var id = element.getAttribute('data-plot');
    var spec = data.plots[id];
    if (!spec) return;
    var parsed = parseCsv(spec.csv);
    var labels = spec.labels || parsed.labels;
    var graphLabels = labels.map(escapeHtml);
    var zero = spec.zero || [];
    // Series at round-off level are drawn as the zero they are (the CSV keeps their values).
    parsed.rows.forEach(function (row) {
      for (var k = 0; k < zero.length; k++)
        if (zero[k] && row[k + 1] !== null) row[k + 1] = 0;
    });
    var series = {};
    for (var i = 1; i < labels.length; i++) {
      series[graphLabels[i]] = {
        strokeWidth: spec.widths[i - 1],
        strokePattern: spec.dashed[i - 1] ? [6, 3] : null,
        drawPoints: spec.markers[i - 1] > 0,
        pointSize: spec.markers[i - 1]
      };
    }
    var hidden = document.createElement('div');
    hidden.style.display = 'none';
    element.parentNode.appendChild(hidden);
    var legend = null;
    var state = { showStart: false, fitting: 0 };
    var defaultRange = function () {
      if (spec.range) return spec.range;
      return spec.start && !state.showStart ? spec.start.view : null;
    };
    element.innerHTML = '';
    var readoutDigits = spec.readout_digits || 4, readoutXDigits = spec.readout_x_digits || 6;
    var options = {
      labels: graphLabels,
      xlabel: escapeHtml(spec.x_label),
      ylabel: escapeHtml(spec.y_label),
      colors: spec.colours,
      visibility: spec.visibility,
      series: series,
      valueRange: defaultRange(),
      dateWindow: spec.x_range || null,
      connectSeparatedPoints: true,
      highlightCircleSize: 3,
      gridLineColor: '#e4e8ee',
      axisLineColor: '#9aa3b2',
      axisLabelFontSize: 11,
      xLabelHeight: 16,
      yLabelWidth: 16,
      axes: {
        y: { axisLabelWidth: 40, ticker: ticker, valueFormatter: function (v) { return formatSignificant(v, readoutDigits); } },
        x: { axisLabelWidth: 60, ticker: ticker, valueFormatter: function (v) { return formatSignificant(v, readoutXDigits); } }
      },
      legend: 'always',
      labelsDiv: hidden,
      legendFormatter: function (d) {
        if (!legend) return '';
        legend.x.textContent = d.x === undefined || d.x === null ? '' : spec.x_label + ' = ' + d.xHTML;
        for (var k = 0; k < legend.series.length; k++) {
          var s = d.series[k];
          legend.series[k].innerHTML = !zero[k] && s && s.isVisible && s.yHTML !== undefined && d.x !== undefined ? '= ' + s.yHTML : '';
        }
        return '';
      },
      drawCallback: function (graph) { fitLabelWidth(graph, state); },
      // dygraphs clips its canvas to the plot area and clears only inside the clip: once
      // fitLabelWidth has moved the area right, the old y-axis line would stay beside the new.
      // The canvas is cleared whole, then clipped again as dygraphs left it.
      underlayCallback: function (ctx, area) {
        ctx.restore();
        ctx.clearRect(0, 0, ctx.canvas.width, ctx.canvas.height);
        ctx.save();
        ctx.beginPath();
        ctx.rect(area.x, area.y, area.w, area.h);
        ctx.clip();
      },
      // Double-click restores the plot's own ranges (the whole run in x; the run after its
      // start, or the full range, as the toggle has it), not dygraphs' bare autoscale.
      interactionModel: Object.assign({}, Dygraph.defaultInteractionModel, {
        dblclick: function (event, graph, context) {
          if (context.cancelNextDblclick) { context.cancelNextDblclick = false; return; }
          if (event.altKey || event.shiftKey) return;
          graph.updateOptions({ dateWindow: spec.x_range || null, valueRange: defaultRange() });
        }
      }),
      animatedZooms: false
    };
    var graph = new Dygraph(element, parsed.rows, options);
    legend = buildLegend(document.getElementById(id + '-legend'), labels, spec, graph);
    var toggle = document.querySelector('button[data-range-toggle="' + id + '"]');
    if (toggle && spec.start) {
      toggle.hidden = false;
      toggle.addEventListener('click', function () {
        state.showStart = !state.showStart;
        toggle.textContent = state.showStart ? spec.start.hide : spec.start.show;
        toggle.setAttribute('aria-pressed', state.showStart ? 'true' : 'false');
        graph.updateOptions({ valueRange: defaultRange() });
      });
    }
    graphs.push({ graph: graph, group: spec.group, id: id });
  }

  function setUpPlots() {
    if (typeof Dygraph === 'undefined') return;
    var elements = document.querySelectorAll('.plot-area[data-plot]');
    for (var i = 0; i < elements.length; i++) makePlot(elements[i]);
    // Zoom and hover follow across the plots of one group (same x quantity).
    var groups = {};
    graphs.forEach(function (g) { (groups[g.group] = groups[g.group] || []).push(g.graph); });
    if (typeof Dygraph.synchronize === 'function') {
      Object.keys(groups).forEach(function (name) {
        if (groups[name].length > 1) Dygraph.synchronize(groups[name], { selection: true, zoom: true, range: false });
      });
    }
  }

  /** Print: open the collapsed blocks and redraw plots at the printed width. */
  function resizeAll() { graphs.forEach(function (g) { g.graph.resize(); }); }
  window.addEventListener('beforeprint', resizeAll);
  window.addEventListener('afterprint', resizeAll);
  if (window.matchMedia) {
    var print = window.matchMedia('print');
    if (print.addEventListener) print.addEventListener('change', resizeAll);
  }

  setUpDownloads();
  setUpPlots();
  window.upanelReport = {
    graphs: graphs.map(function (g) { return g.graph; }),
    plots: graphs.map(function (g) { return { id: g.id, graph: g.graph }; }),
    formatTicks: formatTicks,
    formatSignificant: formatSignificant
  };
})();
