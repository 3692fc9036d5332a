# module render_cpu
