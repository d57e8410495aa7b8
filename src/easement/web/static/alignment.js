export function initAlignment(){}
