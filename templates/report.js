// upanel report: plot set-up from the page's data (CSV text and options made by the report
// code), CSV downloads, legends with series toggles, print sizing. Numbers are formatted by
// the report code (tables, captions) and by dygraphs (axes, hover read-outs), never here.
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
      label.appendChild(readout);
      element.appendChild(label);
      readouts.push(readout);
    }
    return { x: x, series: readouts };
  }

  function makePlot(element) {
    var id = element.getAttribute('data-plot');
    var spec = data.plots[id];
    if (!spec) return;
    var parsed = parseCsv(spec.csv);
    var labels = spec.labels || parsed.labels;
    var graphLabels = labels.map(escapeHtml);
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
    element.innerHTML = '';
    var options = {
      labels: graphLabels,
      xlabel: escapeHtml(spec.x_label),
      ylabel: escapeHtml(spec.y_label),
      colors: spec.colours,
      visibility: spec.visibility,
      series: series,
      digitsAfterDecimal: spec.digits,
      valueRange: spec.range,
      dateWindow: spec.x_range || null,
      connectSeparatedPoints: true,
      highlightCircleSize: 3,
      gridLineColor: '#e4e8ee',
      axisLineColor: '#9aa3b2',
      axisLabelFontSize: 11,
      xLabelHeight: 16,
      yLabelWidth: 16,
      axes: { y: { axisLabelWidth: 58 }, x: { axisLabelWidth: 60 } },
      legend: 'always',
      labelsDiv: hidden,
      legendFormatter: function (d) {
        if (!legend) return '';
        legend.x.textContent = d.x === undefined || d.x === null ? '' : spec.x_label + ' = ' + d.xHTML;
        for (var k = 0; k < legend.series.length; k++) {
          var s = d.series[k];
          legend.series[k].innerHTML = s && s.isVisible && s.yHTML !== undefined && d.x !== undefined ? '= ' + s.yHTML : '';
        }
        return '';
      },
      animatedZooms: false
    };
    var graph = new Dygraph(element, parsed.rows, options);
    legend = buildLegend(document.getElementById(id + '-legend'), labels, spec, graph);
    graphs.push({ graph: graph, group: spec.group });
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
  window.upanelReport = { graphs: graphs.map(function (g) { return g.graph; }) };
})();
