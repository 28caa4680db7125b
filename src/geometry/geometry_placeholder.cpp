// placeholder: filled by the layer's implementation
