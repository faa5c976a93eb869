// Script errors shown on the page itself (a module that fails to load says nothing otherwise).
window.addEventListener('error', (e) => {
  const box = document.getElementById('error');
  if (box) box.textContent = 'error: ' + (e.message || e.type) + (e.filename ? ' (' + e.filename + ':' + e.lineno + ')' : '');
}, true);
window.addEventListener('unhandledrejection', (e) => {
  const box = document.getElementById('error');
  if (box) box.textContent = 'error: ' + e.reason;
});
