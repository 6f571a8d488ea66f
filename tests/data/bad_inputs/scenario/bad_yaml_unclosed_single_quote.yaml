name: unclosed_single_quote
ik:
  mode: 'task
