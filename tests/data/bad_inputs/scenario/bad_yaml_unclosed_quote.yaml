name: unclosed_quote
duration: 5
description: "a description whose closing quote was forgotten
