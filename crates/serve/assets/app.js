// The explorer page's script (placeholder: the page author fills it).
