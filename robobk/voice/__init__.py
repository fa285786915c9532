"""Voice commands: offline keyword spotting (pocketsphinx) posting panel controls through the
net with source ``user:voice`` (see docs/panel.md, Voice).

- :mod:`robobk.voice.config`: ``models/voice.yaml``, its schema and ranges;
- :mod:`robobk.voice.spotter`: the keyword spotter and the audio sources (a WAV file or stream);
- :mod:`robobk.voice.commands`: a heard phrase → the control's signal in the current place;
- :mod:`robobk.voice.corpus`: speech synthesised with espeak-ng, mixed with noise and babble
  by sox (the tests and the benchmark).
"""
