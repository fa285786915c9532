# Voice commands (robobk serve --voice SRC; read by robobk.voice.config.load_voice_config).
# Offline keyword spotting with pocketsphinx's English model: each phrase, when heard,
# posts what its panel control posts in the current place (models/panel.yaml), like that
# button, with source "user:voice"; the net decides.  A caregiver's control (Release stop)
# may never be given a phrase: voice never leaves the latched stop.
sample_rate: 16000        # Hz of the audio read (the model's rate; a WAV at another rate is refused)
chunk_s: 0.1              # audio given to the spotter per step (s), 0.02..0.5: the latency's step
repeat_s: 0.5             # the same command heard again within this long is one command (s), 0..5
phone_loop_log10: -2      # the phone loop's probability exponent (kws_plp), -6..0: the rival a phrase must beat
commands:
  # phrase: words of the model's dictionary; threshold_log10: the keyphrase threshold's
  # exponent, -80..0 (closer to 0: fewer false commands, more missed ones), chosen on the
  # synthesised corpus (docs/panel.md, Voice): permissive for stop (a false stop halts the
  # arm), strict for what moves it (a false resume or next bite would move it)
  - {phrase: stop, control: stop, threshold_log10: -20}
  - {phrase: pause, control: pause, threshold_log10: -5}
  - {phrase: resume, control: resume, threshold_log10: -10}
  - {phrase: next bite, control: next, threshold_log10: -15}
