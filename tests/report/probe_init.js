// Installed before any page script: records script errors and failed resources (img, video,
// script) in window.__upanelProbe for probe_check.js.
(function () {
  var errors = [];
  window.__upanelProbe = { errors: errors };
  window.addEventListener('error', function (event) {
    var target = event.target;
    if (target && target !== window && target.tagName) {
      var src = String(target.currentSrc || target.src || target.href || '');
      errors.push('resource failed: <' + target.tagName.toLowerCase() + '> ' + src.slice(0, 80));
    } else {
      errors.push('error: ' + (event.message || String(event.error)));
    }
  }, true);
  window.addEventListener('unhandledrejection', function (event) { errors.push('unhandled rejection: ' + String(event.reason)); });
})();
