"""The null external controller: answers (0.3, 0) at once, to measure what the protocol costs.

A run with it against one with the built-in controller shows the price of a
frame's round trip (sending the inputs, the reply); ask for the inputs whose
cost you want to see:

    lavender run null.yaml --allow-external --set 'controller.external.inputs=[rgb, depth, labels, mask]'
"""

import lavender.external


def null_controller(obs):
    return 0.3, 0.0


if __name__ == "__main__":
    lavender.external.serve(null_controller)
