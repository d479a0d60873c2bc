# live_view: the operator's view
fps: 10
