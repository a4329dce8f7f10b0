# slf-view: the GL viewer of cooked scenes (built in the next step).
