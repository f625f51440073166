// Configure require.js before it loads: the widget manager's AMD modules then resolve to this
// book's own copy (in _static/html-manager/), so the icon fonts it loads come from the book too;
// the live panels' front end (anywidget, from the pinned Python wheel) is served the same way.
var require = {
  paths: {
    "@jupyter-widgets/html-manager/dist": new URL("html-manager", document.currentScript.src).href,
    "anywidget": new URL("anywidget/index", document.currentScript.src).href,
  },
};
